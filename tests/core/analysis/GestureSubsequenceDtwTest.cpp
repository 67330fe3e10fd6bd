// The subsequence-DTW baseline of gesture recognition (GestureMetric::Dtw): an example embedded
// in a stream of rest poses is detected at its last frame and nowhere else; rest alone, or
// another gesture stopped halfway, gives no event; an example performed slower is found where
// the fixed window misses it; through the vocabulary, a cost never exceeds the landmark metric's
// distance of the window ending at the same frame, a frame without skeleton gives no cost, and
// the metric round-trips through the vocabulary file.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "MotionTestClips.h"
#include "TaggedMotion.h"
#include "segue/analysis/GestureRecognition.h"
#include "segue/analysis/SubsequenceDtw.h"

namespace segue {
namespace {

// The DTW metric, each gesture scored by its single nearest example: the synthetic examples are
// four different stretches of one motion, not repetitions of one movement.
GestureFeatureSpec dtwSpec() {
  GestureFeatureSpec spec;
  spec.metric = GestureMetric::Dtw;
  spec.nearest = 1;
  return spec;
}

// One landmark reaching out at constant speed from rest (the origin) to 1, along +x for
// gesture 0 and +y for gesture 1, in `frames` frames.
std::vector<float> reach(int axis, int frames) {
  std::vector<float> poses(static_cast<std::size_t>(frames) * 3, 0.0F);
  for (int f = 0; f < frames; ++f) {
    poses[static_cast<std::size_t>(f) * 3 + static_cast<std::size_t>(axis)] =
        static_cast<float>(f) / static_cast<float>(frames - 1);
  }
  return poses;
}

// Templates of 12 poses, 4 frames apart (as the default spec): every 4th frame of a reach of 45.
std::vector<float> sampled(const std::vector<float>& frames) {
  std::vector<float> poses;
  for (std::size_t f = 0; f < frames.size() / 3; f += 4)
    poses.insert(poses.end(), frames.begin() + 3 * f, frames.begin() + 3 * f + 3);
  return poses;
}

// The DTW metric's detector with a threshold for reaches 1 long.
GestureDetectorOptions reachDetector() {
  GestureDetectorOptions options = defaultDetectorOptions(GestureMetric::Dtw);
  options.threshold = 0.1;
  return options;
}

// The stream through DTW and the detector: the events, and the costs per frame (two gestures
// then the background's NaN, as GestureScorer gives them).
struct Streamed {
  std::vector<GestureEvent> events;
  std::vector<float> costs;
};
Streamed stream(const DtwTemplateSet& templates, const std::vector<float>& poses) {
  SubsequenceDtw dtw(templates, 4, 1);
  GestureDetector detector(reachDetector());
  Streamed out;
  std::vector<float> row(3, std::numeric_limits<float>::quiet_NaN());
  const auto frames = static_cast<std::int64_t>(poses.size() / 3);
  for (std::int64_t f = 0; f < frames + 8; ++f) {  // more frames settle the look-ahead
    if (f < frames) {
      dtw.push(poses.data() + 3 * f, std::span<float>(row.data(), 2));
    } else {
      std::fill(row.begin(), row.end(), std::numeric_limits<float>::quiet_NaN());
    }
    out.costs.insert(out.costs.end(), row.begin(), row.end());
    if (auto event = detector.push(f, row)) out.events.push_back(*event);
  }
  return out;
}

TEST(SubsequenceDtw, AnExampleEmbeddedInAStreamIsDetectedAtItsEnd) {
  const std::vector<float> right = sampled(reach(0, 45));
  const std::vector<float> up = sampled(reach(1, 45));
  const std::vector<const float*> windows{right.data(), up.data()};
  const std::vector<int> classes{0, 1};
  const DtwTemplateSet templates = DtwTemplateSet::build(windows, classes, 2, 12, 1);

  // 50 frames of rest, the reach to the right (45 frames), 50 of rest (the arm drops at once).
  std::vector<float> poses(50 * 3, 0.0F);
  const std::vector<float> performed = reach(0, 45);
  poses.insert(poses.end(), performed.begin(), performed.end());
  poses.resize(poses.size() + 50 * 3, 0.0F);
  const std::int64_t end = 50 + 44;
  const Streamed streamed = stream(templates, poses);
  for (const auto& e : streamed.events)
    std::printf("ev %d %ld %g\n", e.gesture, static_cast<long>(e.matchedFrame), e.distance);
  for (std::size_t f = 40; f < 150; ++f)
    std::printf("%zu %g %g\n", f, streamed.costs[f * 3], streamed.costs[f * 3 + 1]);
  ASSERT_EQ(streamed.events.size(), 1U);
  EXPECT_EQ(streamed.events[0].gesture, 0);
  EXPECT_EQ(streamed.events[0].matchedFrame, end);
  EXPECT_EQ(streamed.events[0].frame, end + reachDetector().peakFrames);  // the declared latency
  EXPECT_LT(streamed.events[0].distance, 1e-6);  // the example itself aligns at no cost
  for (std::int64_t f = 0; f < static_cast<std::int64_t>(poses.size() / 3); ++f) {
    if (f != end) {
      EXPECT_GT(streamed.costs[static_cast<std::size_t>(f) * 3], 1e-3F) << f;
    }
  }

  // Rest alone, and the reach up stopped halfway: no event.
  EXPECT_TRUE(stream(templates, std::vector<float>(150 * 3, 0.0F)).events.empty());
  std::vector<float> halfway(50 * 3, 0.0F);
  const std::vector<float> upward = reach(1, 45);
  halfway.insert(halfway.end(), upward.begin(), upward.begin() + 22 * 3);
  halfway.resize(halfway.size() + 50 * 3, 0.0F);
  EXPECT_TRUE(stream(templates, halfway).events.empty());
}

TEST(SubsequenceDtw, AReachPerformedSlowerIsFoundWhereTheFixedWindowMissesIt) {
  const std::vector<float> right = sampled(reach(0, 45));
  const std::vector<float> up = sampled(reach(1, 45));
  const std::vector<const float*> windows{right.data(), up.data()};
  const std::vector<int> classes{0, 1};
  const DtwTemplateSet templates = DtwTemplateSet::build(windows, classes, 2, 12, 1);
  // The reach to the right over 67 frames (one and a half times slower).
  std::vector<float> poses(50 * 3, 0.0F);
  const std::vector<float> slow = reach(0, 67);
  poses.insert(poses.end(), slow.begin(), slow.end());
  poses.resize(poses.size() + 50 * 3, 0.0F);
  const std::int64_t end = 50 + 66;
  const Streamed streamed = stream(templates, poses);
  ASSERT_EQ(streamed.events.size(), 1U);
  EXPECT_EQ(streamed.events[0].gesture, 0);
  EXPECT_LE(std::abs(streamed.events[0].matchedFrame - end), 4);
  // The fixed window ending at the slow reach's end: its 12 poses against the template's.
  float window = 0.0F;
  for (int k = 0; k < 12; ++k) {
    const std::int64_t f = end - 4 * (11 - k);
    window +=
        std::abs(poses[static_cast<std::size_t>(f) * 3] - right[static_cast<std::size_t>(k) * 3]);
  }
  window /= 12.0F;
  EXPECT_GT(window, 2.0 * streamed.events[0].distance)
      << "window " << window << ", DTW " << streamed.events[0].distance;
  EXPECT_GT(window, reachDetector().threshold);
}

TEST(SubsequenceDtw, NeverCostsMoreThanTheWindowEndingAtTheSameFrame) {
  const test::TaggedMotion t = test::taggedMotion();
  const GestureVocabulary dtw = GestureVocabulary::fromTagged(t.tagged, dtwSpec()).value();
  GestureFeatureSpec landmarkSpec = dtwSpec();
  landmarkSpec.metric = GestureMetric::Landmark;
  const GestureVocabulary landmark = GestureVocabulary::fromTagged(t.tagged, landmarkSpec).value();
  // Another take: other noise, and frames 150 .. 159 without skeleton.
  const SkeletonTrack take =
      test::sampleMotion(test::ArticulatedMotion(9), "take", 300, 17.0, 30.0, 0.004, 8);
  SkeletonTrack gappy(take.name(), take.role(), take.jointSetPtr());
  for (std::int64_t f = 0; f < take.frameCount(); ++f) {
    std::vector<TrackingState> states(take.states(f).begin(), take.states(f).end());
    if (f >= 150 && f < 160) std::fill(states.begin(), states.end(), TrackingState::NotTracked);
    gappy.appendFrame(take.timestamp(f), take.positions(f), states, take.confidences(f));
  }
  const GestureTrace dtwTrace = scoreTrack(dtw, gappy).value();
  const GestureTrace landmarkTrace = scoreTrack(landmark, gappy).value();
  ASSERT_EQ(dtwTrace.scores.size(), landmarkTrace.scores.size());
  int compared = 0;
  for (std::size_t f = 0; f < dtwTrace.scores.size() / 3; ++f) {
    const bool missing = f >= 150 && f < 160;
    for (std::size_t g = 0; g < 2; ++g) {
      const float cost = dtwTrace.scores[f * 3 + g];
      EXPECT_EQ(std::isnan(cost), missing) << f;
      const float window = landmarkTrace.scores[f * 3 + g];
      if (std::isnan(window)) continue;
      EXPECT_LE(cost, window + 1e-5F) << f << ":" << g;
      ++compared;
    }
    EXPECT_TRUE(std::isnan(dtwTrace.scores[f * 3 + 2]));  // no background score
  }
  EXPECT_GT(compared, 400);
}

TEST(SubsequenceDtw, TheMetricRoundTripsThroughTheVocabularyFile) {
  const test::TaggedMotion t = test::taggedMotion();
  const GestureVocabulary built = GestureVocabulary::fromTagged(t.tagged, dtwSpec()).value();
  EXPECT_NE(built.toJson().find("\"metric\":\"dtw\""), std::string::npos);
  Result<GestureVocabulary> read = GestureVocabulary::fromJson(built.toJson(), "v.json");
  ASSERT_TRUE(read.isOk()) << read.status().describe();
  EXPECT_EQ(read->spec().metric, GestureMetric::Dtw);
  EXPECT_EQ(read->dtwTemplates().templateCount(), built.dtwTemplates().templateCount());
  const SkeletonTrack stream =
      test::sampleMotion(test::ArticulatedMotion(9), "take", 60, 17.0, 30.0, 0.004, 8);
  const std::vector<float> again = scoreTrack(*read, stream)->scores;
  const std::vector<float> scores = scoreTrack(built, stream)->scores;
  ASSERT_EQ(again.size(), scores.size());
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (i % 3 == 2) continue;  // the background's NaN
    EXPECT_EQ(again[i], scores[i]) << i;
  }
}

}  // namespace
}  // namespace segue
