#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "segue/analysis/HoltJointFilter.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/Smoothness.h"

namespace segue {
namespace {

SkeletonTrack trackOf(std::int64_t frames,
                      const std::function<Eigen::Vector3f(std::int64_t, int)>& at) {
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  std::vector<Eigen::Vector3f> p(20);
  const std::vector<TrackingState> tracked(20, TrackingState::Tracked);
  const std::vector<float> confidences(20, 1.0F);
  for (std::int64_t f = 0; f < frames; ++f) {
    for (int j = 0; j < 20; ++j)
      p[static_cast<std::size_t>(j)] = at(f, j);
    track.appendFrame(static_cast<double>(f) / 30.0, p, tracked, confidences);
  }
  return track;
}

TEST(HoltJointFilter, FollowsTheSdkAlgorithmOnAStep) {
  // x jumps from 0 to 1 at frame 1. Frame 0 passes through. Frame 1: level (0 + 1) / 2 = 0.5,
  // trend 0.5 * 0.5 = 0.25, forecast 0.5 + 0.5 * 0.25 = 0.625, which is 0.375 from the raw 1:
  // more than the 0.04 m allowed, so it is pulled to 1 - 0.04 = 0.96.
  const auto track =
      trackOf(3, [](std::int64_t f, int) { return Eigen::Vector3f(f == 0 ? 0.0F : 1.0F, 0, 2); });
  auto filtered = HoltJointFilter{}.run(track);
  ASSERT_TRUE(filtered.isOk());
  EXPECT_EQ(filtered->role(), TrackRole::Derived);
  EXPECT_FLOAT_EQ(filtered->position(0, 3).x(), 0.0F);
  EXPECT_NEAR(filtered->position(1, 3).x(), 0.96F, 1e-6F);
  // Frame 2: step 1 - 0.5 = 0.5 > jitter radius, so the raw 1 enters; level
  // 0.5 * 1 + 0.5 * (0.5 + 0.25) = 0.875, trend 0.5 * 0.375 + 0.5 * 0.25 = 0.3125, forecast
  // 0.875 + 0.15625 = 1.03125, within 0.04 of 1: kept.
  EXPECT_NEAR(filtered->position(2, 3).x(), 1.03125F, 1e-6F);
  EXPECT_NEAR(filtered->position(2, 3).z(), 2.0F, 1e-6F);
}

TEST(HoltJointFilter, UntrackedJointsRestartAndBadParametersAreRefused) {
  auto track =
      trackOf(4, [](std::int64_t f, int) { return Eigen::Vector3f(static_cast<float>(f), 0, 2); });
  track.states(2)[0] = TrackingState::NotTracked;
  auto filtered = HoltJointFilter{}.run(track);
  ASSERT_TRUE(filtered.isOk());
  EXPECT_FLOAT_EQ(filtered->position(2, 0).x(), 2.0F);  // passed through
  EXPECT_FLOAT_EQ(filtered->position(3, 0).x(), 3.0F);  // first sample after the restart
  EXPECT_FALSE(HoltJointFilter{.smoothing = 1.0F}.run(track).isOk());
  EXPECT_FALSE(HoltJointFilter{.jitterRadius = 0.0F}.run(track).isOk());
}

TEST(Smoothness, ConstantVelocityGivesTheStepTimesTheFeatureCount) {
  // The five feature joints move 1 cm per frame along x, the hip centre stays: every
  // DistPose(t, t + 1) is 5 x 0.01 m, and so is their mean.
  const auto track = trackOf(40, [](std::int64_t f, int j) {
    const bool feature = j == 3 || j == 7 || j == 11 || j == 15 || j == 19;
    return Eigen::Vector3f(feature ? 0.01F * static_cast<float>(f) : 0.0F,
                           0.1F * static_cast<float>(j), 2.0F);
  });
  auto result = smoothness(track, {});
  ASSERT_TRUE(result.isOk()) << result.status().describe();
  EXPECT_NEAR(result->meanDistMotion, 0.05, 1e-5);
  EXPECT_EQ(result->terms, 40 - 2 * 5);  // t = 4 .. 33
  EXPECT_EQ(result->skippedTerms, 0);
}

// Fig. 4 compares tracks of one capture: on the pairs every track defines, so a track with a
// hole is not compared on fewer, different frames than the others.
TEST(Smoothness, TracksAreComparedOnTheirCommonPairs) {
  // The feature joints speed up: 1 cm per frame at the start, more later, so the mean depends
  // on which pairs enter it.
  const auto speeding = [](std::int64_t f, int j) {
    const bool feature = j == 3 || j == 7 || j == 11 || j == 15 || j == 19;
    const auto t = static_cast<float>(f);
    return Eigen::Vector3f(feature ? 0.01F * t + 0.0005F * t * t : 0.0F,
                           0.1F * static_cast<float>(j), 2.0F);
  };
  const SkeletonTrack whole = trackOf(40, speeding);
  SkeletonTrack holed = whole;
  for (std::int64_t f = 28; f <= 30; ++f) {
    for (auto& s : holed.states(f))
      s = TrackingState::NotTracked;
  }
  const auto own = smoothness(whole, {});
  const auto holedOwn = smoothness(holed, {});
  ASSERT_TRUE(own.isOk() && holedOwn.isOk());
  EXPECT_EQ(own->terms, 30);
  EXPECT_LT(holedOwn->terms, own->terms);
  EXPECT_GT(own->meanDistMotion, holedOwn->meanDistMotion + 1e-4);  // the late, fast pairs

  const SkeletonTrack* tracks[] = {&whole, nullptr, &holed};
  const auto common = smoothnessOnCommonPairs(tracks, {});
  ASSERT_EQ(common.size(), 3U);
  ASSERT_TRUE(common[0].isOk()) << common[0].status().describe();
  ASSERT_TRUE(common[2].isOk()) << common[2].status().describe();
  EXPECT_EQ(common[1].status().code(), StatusCode::NotFound);
  EXPECT_EQ(common[0]->terms, holedOwn->terms);
  EXPECT_EQ(common[2]->terms, holedOwn->terms);
  EXPECT_EQ(common[0]->skippedTerms, holedOwn->skippedTerms);
  // The same pairs of the same motion: the same mean.
  EXPECT_NEAR(common[0]->meanDistMotion, holedOwn->meanDistMotion, 1e-9);
  EXPECT_NEAR(common[2]->meanDistMotion, holedOwn->meanDistMotion, 1e-9);

  // A track whose whole pairs lie where the first track has none is left out, not everyone.
  SkeletonTrack early = whole;
  SkeletonTrack late = whole;
  for (std::int64_t f = 0; f < 40; ++f) {
    for (auto& s : (f < 20 ? late : early).states(f))
      s = TrackingState::NotTracked;
  }
  const SkeletonTrack* disjoint[] = {&late, &early};
  const auto apart = smoothnessOnCommonPairs(disjoint, {});
  ASSERT_TRUE(apart[0].isOk()) << apart[0].status().describe();
  EXPECT_NE(apart[1].status().message().find("none of its"), std::string::npos)
      << apart[1].status().describe();

  const SkeletonTrack shorter = trackOf(30, speeding);
  const SkeletonTrack* mismatched[] = {&whole, &shorter};
  const auto refused = smoothnessOnCommonPairs(mismatched, {});
  EXPECT_FALSE(refused[0].isOk());
  EXPECT_NE(refused[1].status().message().find("40 and 30 frames"), std::string::npos)
      << refused[1].status().describe();
}

// Smoothness and self-loops on every built-in joint set: OpenNI/NiTE has no pelvis joint, so its
// hip centre is halfway between the hips, as DistPose takes it.
class OnEveryJointSet : public ::testing::TestWithParam<const JointSet*> {
 protected:
  // The five feature landmarks follow `offset(f)` along x; the other joints stand still.
  SkeletonTrack track(std::int64_t frames, const std::function<float(std::int64_t)>& offset) {
    const JointSet& joints = *GetParam();
    std::vector<int> moving;
    for (Anatomy a : FeatureSpec::defaultJoints())
      moving.push_back(*joints.indexOf(a));
    const auto count = static_cast<std::size_t>(joints.size());
    SkeletonTrack t("sensor", TrackRole::Sensor, sharedJointSet(joints));
    std::vector<Eigen::Vector3f> p(count);
    for (std::int64_t f = 0; f < frames; ++f) {
      for (std::size_t j = 0; j < count; ++j) {
        const bool feature =
            std::find(moving.begin(), moving.end(), static_cast<int>(j)) != moving.end();
        p[j] = Eigen::Vector3f(feature ? offset(f) : 0.0F, 0.1F * static_cast<float>(j), 2.0F);
      }
      t.appendFrame(static_cast<double>(f) / 30.0, p,
                    std::vector<TrackingState>(count, TrackingState::Tracked),
                    std::vector<float>(count, 1.0F));
    }
    return t;
  }
};

TEST_P(OnEveryJointSet, SmoothnessOfConstantVelocityIsTheStepTimesTheFeatureCount) {
  const auto moving = track(40, [](std::int64_t f) { return 0.01F * static_cast<float>(f); });
  auto result = smoothness(moving, {});
  ASSERT_TRUE(result.isOk()) << result.status().describe();
  EXPECT_NEAR(result->meanDistMotion, 0.05, 1e-5);
  EXPECT_EQ(result->terms, 30);
}

TEST_P(OnEveryJointSet, APeriodicMotionLoopsAtItsPeriod) {
  // A 1 s swing of the hands, head and feet, repeated four times at 30 fps.
  const auto swinging = track(120, [](std::int64_t f) {
    return 0.3F * std::sin(6.2831853F * static_cast<float>(f) / 30.0F);
  });
  auto features = PoseFeatures::extract(swinging, FeatureSpec{});
  ASSERT_TRUE(features.isOk()) << features.status().describe();
  auto loop = detectSelfLoop(*features, 30.0, SelfLoopOptions{});
  ASSERT_TRUE(loop.isOk()) << loop.status().describe();
  EXPECT_NEAR(loop->periodFrames, 30.0, 1.0);
}

INSTANTIATE_TEST_SUITE_P(BuiltInSets, OnEveryJointSet,
                         ::testing::Values(&JointSet::kinectV1(), &JointSet::kinectV2(),
                                           &JointSet::openNI()),
                         [](const auto& param) {
                           return std::string(param.index == 0   ? "kinect_v1"
                                              : param.index == 1 ? "kinect_v2"
                                                                 : "openni");
                         });

TEST(Smoothness, JitterIsLessSmoothAndTheHoltFilterSmoothsIt) {
  std::uint64_t state = 1;
  auto noise = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<float>(static_cast<double>(state >> 11U) * 0x1.0p-53 - 0.5) * 0.04F;
  };
  std::vector<float> jitter(60 * 20 * 3);
  for (float& v : jitter)
    v = noise();
  const auto clean = trackOf(60, [](std::int64_t f, int j) {
    return Eigen::Vector3f(0.005F * static_cast<float>(f), 0.1F * static_cast<float>(j), 2.0F);
  });
  const auto noisy = trackOf(60, [&](std::int64_t f, int j) {
    const std::size_t at = static_cast<std::size_t>(f * 20 + j) * 3;
    return Eigen::Vector3f(0.005F * static_cast<float>(f) + jitter[at],
                           0.1F * static_cast<float>(j) + jitter[at + 1], 2.0F + jitter[at + 2]);
  });
  const auto holt = HoltJointFilter{}.run(noisy);
  ASSERT_TRUE(holt.isOk());
  const double cleanValue = smoothness(clean, {})->meanDistMotion;
  const double noisyValue = smoothness(noisy, {})->meanDistMotion;
  const double holtValue = smoothness(*holt, {})->meanDistMotion;
  EXPECT_LT(cleanValue, holtValue);
  EXPECT_LT(holtValue, noisyValue);
}

TEST(Smoothness, UntrackedFramesAreSkippedAndShortClipsRefused) {
  auto track = trackOf(40, [](std::int64_t f, int j) {
    return Eigen::Vector3f(0.01F * static_cast<float>(f), 0.1F * static_cast<float>(j), 2.0F);
  });
  for (auto& s : track.states(20))
    s = TrackingState::NotTracked;
  auto result = smoothness(track, {});
  ASSERT_TRUE(result.isOk());
  // Frame 20 lies in the windows of pairs t = 14 .. 24 (t + 1 - 5 <= 20 <= t + 1 + 5).
  EXPECT_EQ(result->skippedTerms, 11);
  EXPECT_EQ(result->terms, 30 - 11);
  const auto tooShort = trackOf(10, [](std::int64_t, int) { return Eigen::Vector3f(0, 0, 2); });
  auto refused = smoothness(tooShort, {});
  ASSERT_FALSE(refused.isOk());
  EXPECT_NE(refused.status().message().find("too short"), std::string::npos);
  auto lost = track;
  for (std::int64_t f = 0; f < lost.frameCount(); ++f) {
    for (auto& s : lost.states(f))
      s = TrackingState::NotTracked;
  }
  auto none = smoothness(lost, {});
  ASSERT_FALSE(none.isOk());
  EXPECT_NE(none.status().message().find("no frame has every feature joint tracked"),
            std::string::npos)
      << none.status().describe();
}

}  // namespace
}  // namespace segue
