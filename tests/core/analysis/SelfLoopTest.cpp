// Self-loops on synthetic motion whose repetition and pauses are known exactly: the paper's rule
// against a brute-force search of the full matrix, and the repetition rule's period.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "RandomWalkTrack.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/SimilarityMatrix.h"

namespace segue {
namespace {

constexpr double kFps = 30.0;

// `repetitions` of: `moving` frames lifting the hands and one foot and lowering them again,
// then `still` frames standing still; 1 mm sensor noise on every joint.
SkeletonTrack repeatedGesture(int repetitions, int moving, int still, std::uint64_t seed) {
  const JointSet& joints = JointSet::kinectV1();
  SkeletonTrack track("gesture", TrackRole::Sensor, sharedJointSet(joints));
  test::SeededRandom random(seed);
  const auto count = static_cast<std::size_t>(joints.size());
  std::vector<Eigen::Vector3f> rest(count);
  for (std::size_t j = 0; j < count; ++j) {
    rest[j] = Eigen::Vector3f(0.05F * static_cast<float>(j % 5) - 0.1F,
                              0.1F * static_cast<float>(j) - 0.9F, 2.5F);
  }
  const std::vector<TrackingState> states(count, TrackingState::Tracked);
  const std::vector<float> confidences(count, 1.0F);
  const int period = moving + still;
  std::vector<Eigen::Vector3f> pose(count);
  for (int f = 0; f < repetitions * period; ++f) {
    const int phase = f % period;
    // Up and down once: 0 -> 1 -> 0 over the moving frames, 0 while still.
    const double lift = phase < moving ? 0.5 * (1.0 - std::cos(2.0 * M_PI * phase / moving)) : 0.0;
    // The way up differs from the way down (hands lead, the foot follows), as in real gestures.
    const double late = phase < moving ? std::pow(std::sin(M_PI * phase / moving), 4.0) : 0.0;
    for (std::size_t j = 0; j < count; ++j) {
      pose[j] = rest[j];
      for (int axis = 0; axis < 3; ++axis)
        pose[j][axis] += static_cast<float>(0.001 * random.normal());
    }
    auto move = [&](const char* name, Eigen::Vector3f offset) {
      pose[static_cast<std::size_t>(*joints.indexOf(name))] += offset;
    };
    move("HandLeft", Eigen::Vector3f(0.3F, -0.6F, 0.0F) * static_cast<float>(lift));
    move("HandRight", Eigen::Vector3f(-0.3F, -0.6F, 0.0F) * static_cast<float>(lift));
    move("FootRight", Eigen::Vector3f(0.0F, -0.2F, -0.3F) * static_cast<float>(late));
    track.appendFrame(f / kFps, pose, states, confidences);
  }
  return track;
}

PoseFeatures features(const SkeletonTrack& track) {
  Result<PoseFeatures> extracted = PoseFeatures::extract(track, FeatureSpec{});
  EXPECT_TRUE(extracted.isOk()) << extracted.status().describe();
  return std::move(extracted).value();
}

// The paper's rule by exhaustive search of the full matrix.
SelfLoop bruteForcePaperRule(const PoseFeatures& clip, const SelfLoopOptions& options) {
  const SimilarityMatrix matrix = computeSimilarityMatrixReference(clip, clip, options.window);
  const auto minLag = static_cast<std::int64_t>(std::ceil(options.minLoopSeconds * kFps - 1e-9));
  const double frames = static_cast<double>(clip.frameCount());
  SelfLoop best;
  best.weightedCost = std::numeric_limits<double>::infinity();
  for (std::int64_t p = 0; p < clip.frameCount(); ++p) {
    for (std::int64_t q = p + minLag; q < clip.frameCount(); ++q) {
      const float d = matrix.at(p, q);
      if (!(d < options.threshold)) continue;
      const double w = std::pow(static_cast<double>(q - p) / frames, 2.0) * d;
      if (w < best.weightedCost) {
        best.weightedCost = w;
        best.to = p;
        best.from = q;
        best.cost = d;
      }
    }
  }
  return best;
}

// Share of frames p .. q moving faster than the rule's pause speed (0.2 of the 90th percentile).
double movingShare(const std::vector<float>& speed, std::int64_t p, std::int64_t q) {
  std::vector<float> sorted = speed;
  std::sort(sorted.begin(), sorted.end());
  const double still =
      0.2 * sorted[static_cast<std::size_t>(0.9 * static_cast<double>(sorted.size() - 1))];
  int moving = 0;
  for (std::int64_t t = p; t <= q; ++t)
    moving += speed[static_cast<std::size_t>(t)] >= still ? 1 : 0;
  return static_cast<double>(moving) / static_cast<double>(q - p + 1);
}

TEST(SelfLoop, PaperRuleEqualsExhaustiveSearchAndPrefersTheShortestLoopInAPause) {
  // 30 moving + 40 still frames, 6 times: pauses long enough to hold a 0.5 s loop.
  const PoseFeatures clip = features(repeatedGesture(6, 30, 40, 1));
  SelfLoopOptions options;
  options.rule = SelfLoopRule::Paper;
  options.tileSize = 64;  // several tiles
  Result<SelfLoop> loop = detectSelfLoop(clip, kFps, options);
  ASSERT_TRUE(loop.isOk()) << loop.status().describe();
  const SelfLoop expected = bruteForcePaperRule(clip, options);
  EXPECT_EQ(loop->to, expected.to);
  EXPECT_EQ(loop->from, expected.from);
  EXPECT_NEAR(loop->cost, expected.cost, 1e-4 * expected.cost);
  EXPECT_NEAR(loop->weightedCost, expected.weightedCost, 1e-4 * expected.weightedCost);
  EXPECT_EQ(loop->length, loop->from - loop->to);
  EXPECT_EQ(loop->periodFrames, 0.0);
  EXPECT_EQ(loop->parameters.rule, SelfLoopRule::Paper);
  // The shortest allowed loop (15 frames = 0.5 s), inside a pause: no moving frame in it.
  EXPECT_EQ(loop->length, 15);
  EXPECT_NEAR(loop->lengthSeconds, 0.5, 1e-12);
  EXPECT_GE(loop->to % 70, 30) << "starts in the still part of a period";
  EXPECT_EQ(loop->to / 70, loop->from / 70) << "ends in the same pause";
  EXPECT_LT(movingShare(featureSpeed(clip, kFps), loop->to, loop->from), 0.1);
}

TEST(SelfLoop, RepetitionRuleFindsThePeriodAndALoopOverTheMotion) {
  const PoseFeatures clip = features(repeatedGesture(6, 30, 40, 1));
  Result<SelfLoop> loop = detectSelfLoop(clip, kFps, SelfLoopOptions{});  // the default rule
  ASSERT_TRUE(loop.isOk()) << loop.status().describe();
  EXPECT_EQ(loop->parameters.rule, SelfLoopRule::Repetition);
  EXPECT_NEAR(loop->periodFrames, 70.0, 1.0);
  EXPECT_GE(loop->length, 60);  // 70 +- 15 %
  EXPECT_LE(loop->length, 80);
  EXPECT_LT(loop->cost, 0.5F);
  // One period holds one whole movement: about 30 of its 70 frames move.
  EXPECT_GE(movingShare(featureSpeed(clip, kFps), loop->to, loop->from), 0.35);
}

TEST(SelfLoop, LagProfileIsTheMeanOfEachDiagonal) {
  const PoseFeatures clip = features(repeatedGesture(4, 20, 10, 7));
  SelfLoopOptions options;
  options.tileSize = 16;
  options.maxPeriodSeconds = 2.0;  // 60 lags
  Result<LagProfile> profile = computeLagProfile(clip, kFps, options);
  ASSERT_TRUE(profile.isOk()) << profile.status().describe();
  const SimilarityMatrix matrix = computeSimilarityMatrixReference(clip, clip, 5);
  ASSERT_EQ(profile->meanDistMotion.size(), 61U);
  for (std::int64_t lag = 0; lag <= 60; ++lag) {
    double sum = 0.0;
    int count = 0;
    for (std::int64_t p = 0; p + lag < clip.frameCount(); ++p) {
      if (std::isnan(matrix.at(p, p + lag))) continue;
      sum += matrix.at(p, p + lag);
      ++count;
    }
    EXPECT_NEAR(profile->meanDistMotion[static_cast<std::size_t>(lag)], sum / count,
                1e-4 * sum / count + 1e-9)
        << "lag " << lag;
  }
  EXPECT_EQ(profile->meanDistMotion[0], 0.0);
  EXPECT_NEAR(static_cast<double>(profile->periodFrames), 30.0, 1.0);
}

TEST(SelfLoop, NoCandidateIsNotFoundAndBadParametersAreRejected) {
  const PoseFeatures clip = features(repeatedGesture(4, 30, 40, 3));
  SelfLoopOptions strict;
  strict.rule = SelfLoopRule::Paper;
  strict.threshold = 1e-6;  // far below the sensor noise
  EXPECT_EQ(detectSelfLoop(clip, kFps, strict).status().code(), StatusCode::NotFound);
  strict.rule = SelfLoopRule::Repetition;
  EXPECT_EQ(detectSelfLoop(clip, kFps, strict).status().code(), StatusCode::NotFound);

  // A still clip has no repetition.
  const PoseFeatures still = features(repeatedGesture(1, 0, 200, 4));
  const Result<SelfLoop> none = detectSelfLoop(still, kFps, SelfLoopOptions{});
  EXPECT_EQ(none.status().code(), StatusCode::NotFound) << none.status().describe();

  // 20 frames with N = 5 hold lags up to 10, under the 15-frame minimum.
  const PoseFeatures shortClip = features(repeatedGesture(1, 20, 0, 5));
  const Result<SelfLoop> tooShort = detectSelfLoop(shortClip, kFps, SelfLoopOptions{});
  EXPECT_EQ(tooShort.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(tooShort.status().message().find("too short"), std::string::npos);

  for (auto breakIt : std::vector<void (*)(SelfLoopOptions&)>{
           [](SelfLoopOptions& o) { o.window = 0; },
           [](SelfLoopOptions& o) { o.threshold = -1.0; },
           [](SelfLoopOptions& o) { o.minLoopSeconds = 0.0; },
           [](SelfLoopOptions& o) { o.maxPeriodSeconds = 0.1; },
           [](SelfLoopOptions& o) { o.periodTolerance = 0.9; },
           [](SelfLoopOptions& o) { o.pauseSpeedFraction = 1.0; },
           [](SelfLoopOptions& o) { o.tileSize = 1; },
       }) {
    SelfLoopOptions options;
    breakIt(options);
    EXPECT_EQ(detectSelfLoop(clip, kFps, options).status().code(), StatusCode::InvalidArgument);
  }
  EXPECT_EQ(detectSelfLoop(clip, 0.0, SelfLoopOptions{}).status().code(),
            StatusCode::InvalidArgument);
  EXPECT_EQ(selfLoopRuleFromString("paper"), SelfLoopRule::Paper);
  EXPECT_EQ(selfLoopRuleFromString(toString(SelfLoopRule::Repetition)), SelfLoopRule::Repetition);
  EXPECT_FALSE(selfLoopRuleFromString("shortest"));
}

}  // namespace
}  // namespace segue
