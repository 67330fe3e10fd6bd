// Online gesture recognition: body-normalised poses do not depend on where the person stands,
// which way they face or how tall they are; vocabularies round-trip and refuse bad files; the
// detector fires once at the bottom of a dip, stays silent without a skeleton and recovers;
// scoring matches events to tagged actions within the tolerance.

#include "segue/analysis/GestureRecognition.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "MotionTestClips.h"
#include "TaggedMotion.h"
#include "TestPaths.h"

namespace segue {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// `track` moved by `offset`, turned by `angle` about the vertical (y) and scaled by `scale`.
SkeletonTrack transformed(const SkeletonTrack& track, const Eigen::Vector3f& offset, float angle,
                          float scale) {
  SkeletonTrack out(track.name(), track.role(), track.jointSetPtr());
  const Eigen::Matrix3f turn =
      Eigen::AngleAxisf(angle, Eigen::Vector3f::UnitY()).toRotationMatrix();
  std::vector<Eigen::Vector3f> moved;
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    moved.clear();
    for (const Eigen::Vector3f& p : track.positions(f))
      moved.push_back(scale * (turn * p) + offset);
    const auto states = track.states(f);
    const auto confidences = track.confidences(f);
    out.appendFrame(track.timestamp(f), moved, {states.begin(), states.end()},
                    {confidences.begin(), confidences.end()});
  }
  return out;
}

TEST(GesturePoseNormaliser, FeaturesIgnorePositionHeadingAndBodySize) {
  const test::ArticulatedMotion motion(5);
  const SkeletonTrack track = test::sampleMotion(motion, "a", 30);
  const SkeletonTrack other = transformed(track, Eigen::Vector3f(0.8F, -0.2F, 1.5F), 0.7F, 1.25F);
  Result<GesturePoseNormaliser> normaliser =
      GesturePoseNormaliser::create(track.jointSet(), GestureFeatureSpec{});
  ASSERT_TRUE(normaliser.isOk()) << normaliser.status().describe();
  std::vector<float> a(static_cast<std::size_t>(normaliser->featureSize()));
  std::vector<float> b(a.size());
  for (std::int64_t f = 0; f < track.frameCount(); f += 7) {
    ASSERT_TRUE(normaliser->normalise(track.positions(f), track.states(f), a.data()));
    ASSERT_TRUE(normaliser->normalise(other.positions(f), other.states(f), b.data()));
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_NEAR(a[i], b[i], 1e-4F) << f << ":" << i;
  }
  // An untracked landmark: no features rather than wrong ones.
  std::vector<TrackingState> states(track.states(0).begin(), track.states(0).end());
  states[static_cast<std::size_t>(*track.jointSet().indexOf(Anatomy::HandLeft))] =
      TrackingState::NotTracked;
  EXPECT_FALSE(normaliser->normalise(track.positions(0), states, a.data()));
}

TEST(GestureVocabulary, BuildsExamplesAndBackgroundAndRoundTripsThroughJson) {
  const test::TaggedMotion t = test::taggedMotion();
  int skipped = -1;
  Result<GestureVocabulary> vocabulary =
      GestureVocabulary::fromTagged(t.tagged, GestureFeatureSpec{}, &skipped);
  ASSERT_TRUE(vocabulary.isOk()) << vocabulary.status().describe();
  EXPECT_EQ(skipped, 0);
  ASSERT_EQ(vocabulary->gestures().size(), 2U);
  EXPECT_EQ(vocabulary->gestures()[0].name, "lower");  // sorted by name
  EXPECT_EQ(vocabulary->gestures()[1].examples.size(), 4U);
  EXPECT_FALSE(vocabulary->background().empty());
  EXPECT_EQ(vocabulary->jointSetName(), "kinect_v1");

  test::ScratchDir scratch("vocabulary");
  ASSERT_TRUE(vocabulary->write(scratch / "v.json").isOk());
  Result<GestureVocabulary> again = GestureVocabulary::read(scratch / "v.json");
  ASSERT_TRUE(again.isOk()) << again.status().describe();
  EXPECT_EQ(again->toJson(), vocabulary->toJson());
  EXPECT_EQ(again->exampleCount(), vocabulary->exampleCount());
}

TEST(GestureVocabulary, BadFilesAreRefusedNamingTheProblem) {
  const test::TaggedMotion t = test::taggedMotion();
  const std::string good = GestureVocabulary::fromTagged(t.tagged, GestureFeatureSpec{})->toJson();
  struct Case {
    std::string from, to, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"\"kinect_v1\"", "\"my_rig\"", "unknown joint set 'my_rig'"},
           {"\"HandLeft\"", "\"Tail\"", "unknown landmark"},
           {"\"window_samples\":12", "\"window_samples\":1", "window samples"},
           {"\"window_samples\":12", "\"window_samples\":1e400", "not a gesture vocabulary"},
           {"\"segue.gesture_vocabulary\"", "\"something\"", "not a gesture vocabulary"},
       }) {
    std::string text = good;
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    Result<GestureVocabulary> read = GestureVocabulary::fromJson(text, "v.json");
    ASSERT_FALSE(read.isOk()) << c.to;
    EXPECT_NE(read.status().describe().find(c.expected), std::string::npos)
        << read.status().describe();
    EXPECT_NE(read.status().describe().find("v.json"), std::string::npos);
  }
  // A gesture without examples.
  nlohmann::json root = nlohmann::json::parse(good);
  root["gestures"][0]["examples"] = nlohmann::json::array();
  Result<GestureVocabulary> noExamples = GestureVocabulary::fromJson(root.dump(), "v.json");
  ASSERT_FALSE(noExamples.isOk());
  EXPECT_NE(noExamples.status().message().find("has no examples"), std::string::npos)
      << noExamples.status().message();
}

TEST(GestureDetector, FiresOnceAtTheBottomOfADipAfterItsLookAhead) {
  GestureDetectorOptions options;
  options.threshold = 0.5;
  options.peakFrames = 2;
  options.refractoryFrames = 10;
  GestureDetector detector(options);
  // Gesture 0 dips to 0.2 at frame 5; gesture 1 and the background stay at 1.
  const std::vector<float> dip{0.9F, 0.8F, 0.6F, 0.45F, 0.3F, 0.2F, 0.25F, 0.4F, 0.6F, 0.9F};
  std::vector<GestureEvent> events;
  for (std::size_t f = 0; f < dip.size(); ++f) {
    const std::vector<float> scores{dip[f], 1.0F, 1.0F};
    if (auto e = detector.push(static_cast<std::int64_t>(f), scores)) events.push_back(*e);
  }
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].gesture, 0);
  EXPECT_EQ(events[0].matchedFrame, 5);
  EXPECT_EQ(events[0].frame, 7);                             // two frames of look-ahead
  EXPECT_NEAR(events[0].confidence, 1.0 - 0.2 / 1.0, 1e-6);  // against the runner-up's 1.0

  // A score close to the background's is no event (margin), nor is a stream without skeleton.
  GestureDetector strict(options);
  for (std::int64_t f = 0; f < 10; ++f) {
    EXPECT_FALSE(strict.push(f, std::vector<float>{0.3F, 1.0F, 0.32F}));
    EXPECT_FALSE(strict.push(f, std::vector<float>{kNaN, kNaN, kNaN}));
  }
}

TEST(GestureDetector, APerGestureMarginReplacesTheGlobalOneForThatGestureOnly) {
  GestureDetectorOptions options;
  options.peakFrames = 0;
  // Each gesture in turn beats the other by 0.85, inside the default margin of 0.8's reach only
  // for a gesture whose own margin is looser.
  const std::vector<float> firstWins{0.85F, 1.0F, 2.0F};
  const std::vector<float> secondWins{1.0F, 0.85F, 2.0F};
  auto fires = [](const GestureDetectorOptions& o, const std::vector<float>& scores) {
    GestureDetector detector(o);
    return detector.push(0, scores).has_value();
  };
  EXPECT_FALSE(fires(options, firstWins));
  EXPECT_FALSE(fires(options, secondWins));
  options.gestureMargins = {0.9, 0.8};
  EXPECT_TRUE(fires(options, firstWins));
  EXPECT_FALSE(fires(options, secondWins));
  EXPECT_DOUBLE_EQ(options.marginOf(0), 0.9);
  EXPECT_DOUBLE_EQ(options.marginOf(1), 0.8);
  GestureDetector detector(options);
  const std::optional<GestureEvent> event = detector.push(0, firstWins);
  ASSERT_TRUE(event);
  EXPECT_NEAR(event->confidence, 0.15, 1e-6);  // at least 1 - its own margin
}

TEST(GestureVocabulary, PerGestureMarginsRoundTripAndOldFilesHaveNone) {
  const test::TaggedMotion t = test::taggedMotion();
  Result<GestureVocabulary> vocabulary = GestureVocabulary::fromTagged(t.tagged, {});
  ASSERT_TRUE(vocabulary.isOk()) << vocabulary.status().describe();
  EXPECT_TRUE(vocabulary->gestureMargins().empty());          // built without: the global margin
  EXPECT_FALSE(vocabulary->setGestureMargins({0.9}).isOk());  // one per gesture
  EXPECT_FALSE(vocabulary->setGestureMargins({0.9, 1.5}).isOk());  // within (0, 1]
  ASSERT_TRUE(vocabulary->setGestureMargins({0.9, 0.7}).isOk());
  Result<GestureVocabulary> again = GestureVocabulary::fromJson(vocabulary->toJson(), "v.json");
  ASSERT_TRUE(again.isOk()) << again.status().describe();
  EXPECT_EQ(again->gestureMargins(), (std::vector<double>{0.9, 0.7}));
  EXPECT_EQ(again->toJson(), vocabulary->toJson());
  // The detector takes them unless it was given its own.
  EXPECT_EQ(detectorOptionsFor(*again, {}).gestureMargins, again->gestureMargins());
  GestureDetectorOptions own;
  own.gestureMargins = {0.5, 0.5};
  EXPECT_EQ(detectorOptionsFor(*again, own).gestureMargins, own.gestureMargins);

  nlohmann::json root = nlohmann::json::parse(vocabulary->toJson());
  root["gestures"][0].erase("margin");
  Result<GestureVocabulary> partial = GestureVocabulary::fromJson(root.dump(), "v.json");
  ASSERT_FALSE(partial.isOk());
  EXPECT_NE(partial.status().message().find("every gesture or none"), std::string::npos)
      << partial.status().message();
  root["gestures"][1].erase("margin");  // as files from before per-gesture margins
  Result<GestureVocabulary> old = GestureVocabulary::fromJson(root.dump(), "v.json");
  ASSERT_TRUE(old.isOk()) << old.status().describe();
  EXPECT_TRUE(old->gestureMargins().empty());
}

TEST(GestureRecognition, FindsTheTaggedActionsOfAnotherTakeAndStaysSilentWithoutSkeleton) {
  const test::TaggedMotion t = test::taggedMotion();
  Result<GestureVocabulary> vocabulary =
      GestureVocabulary::fromTagged(t.tagged, GestureFeatureSpec{});
  ASSERT_TRUE(vocabulary.isOk());
  // Another take of the motion, 3 mm noise, a person moved, turned and taller; its first
  // 60 frames without skeleton (the person entering).
  const test::ArticulatedMotion motion(9);
  SkeletonTrack take = transformed(test::sampleMotion(motion, "test", 400, 0.0, 30.0, 0.003, 8),
                                   Eigen::Vector3f(0.3F, 0.0F, 0.5F), -0.4F, 1.1F);
  SkeletonTrack gappy(take.name(), take.role(), take.jointSetPtr());
  for (std::int64_t f = 0; f < take.frameCount(); ++f) {
    const auto positions = take.positions(f);
    std::vector<TrackingState> states(take.states(f).begin(), take.states(f).end());
    if (f < 60) std::fill(states.begin(), states.end(), TrackingState::NotTracked);
    const auto confidences = take.confidences(f);
    gappy.appendFrame(take.timestamp(f), {positions.begin(), positions.end()}, states,
                      {confidences.begin(), confidences.end()});
  }
  Result<GestureTrace> trace = scoreTrack(*vocabulary, gappy);
  ASSERT_TRUE(trace.isOk()) << trace.status().describe();
  const auto width = static_cast<std::size_t>(trace->gestures + 1);
  for (std::size_t f = 0; f < 60; ++f)
    EXPECT_TRUE(std::isnan(trace->scores[f * width]));
  const std::vector<GestureEvent> events = detectEvents(*trace, GestureDetectorOptions{});
  std::vector<std::pair<std::int64_t, std::string>> actions;
  for (std::int64_t f = 140; f < 380; f += 80) {  // the actions after the skeleton appears
    actions.emplace_back(f, "raise");
    actions.emplace_back(f + 40, "lower");
  }
  std::vector<GestureScore> scores;
  scoreEvents(*vocabulary, events, actions, 10, scores);
  const GestureScore total = totalScore(scores);
  EXPECT_EQ(total.actions, 6);
  EXPECT_GE(total.recall(), 5.0 / 6.0);
  // The synthetic motion is a sum of sinusoids and passes near a tagged phase now and then.
  EXPECT_GE(total.precision(), 0.7);
  for (const GestureEvent& event : events)
    EXPECT_GE(event.matchedFrame, 60);
}

TEST(GestureScoring, MatchesEachActionOnceWithinTheTolerance) {
  GestureVocabulary vocabulary =
      *GestureVocabulary::fromTagged(test::taggedMotion().tagged, GestureFeatureSpec{});
  // Gesture 1 is "raise". Two detections near the action at 100: one matches, one is extra;
  // one 20 frames late is a false positive.
  const std::vector<GestureEvent> events{
      {1, 103, 101, 0.1, 0.8}, {1, 105, 103, 0.1, 0.8}, {1, 220, 218, 0.1, 0.8}};
  const std::vector<std::pair<std::int64_t, std::string>> actions{{100, "raise"}, {200, "raise"}};
  std::vector<GestureScore> scores;
  scoreEvents(vocabulary, events, actions, 10, scores);
  EXPECT_EQ(scores[1].actions, 2);
  EXPECT_EQ(scores[1].detections, 3);
  EXPECT_EQ(scores[1].truePositives, 1);
  ASSERT_EQ(scores[1].latencies.size(), 1U);
  EXPECT_EQ(scores[1].latencies[0], 3);
  EXPECT_NEAR(scores[1].precision(), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(scores[1].recall(), 0.5, 1e-12);
}

}  // namespace
}  // namespace segue
