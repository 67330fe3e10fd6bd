// The live loop: a person's skeleton stream drives the character. A recognised gesture starts
// the transition to its clip at the very frame it is recognised (the engine adds no frame), a
// person leaving the view silences it and it recovers, and bad mappings are refused by name.

#include "segue/animation/GestureResponse.h"

#include <gtest/gtest.h>

#include <array>

#include "../analysis/MotionTestClips.h"
#include "AnimationFixtures.h"

namespace segue {
namespace {

// Two gestures of one synthetic motion, tagged at its phases 20 and 60 of every 80 frames.
struct Person {
  SkeletonTrack training;
  std::shared_ptr<const GestureVocabulary> vocabulary;
};
Person person() {
  const test::ArticulatedMotion motion(9);
  Person p{test::sampleMotion(motion, "train", 400, 0.0, 30.0, 0.002, 3), nullptr};
  TaggedTrack tagged{"train", &p.training, {}};
  for (std::int64_t f = 60; f < 380; f += 80) {
    tagged.actions.emplace_back(f, "raise");
    tagged.actions.emplace_back(f + 40, "lower");
  }
  const std::array<TaggedTrack, 1> tracks{tagged};
  p.vocabulary = std::make_shared<const GestureVocabulary>(
      GestureVocabulary::fromTagged(tracks, GestureFeatureSpec{}).value());
  return p;
}

struct Loop {
  std::shared_ptr<Animator> animator;
  std::optional<GestureResponder> responder;
};
Loop makeLoop(const Person& p, std::vector<std::pair<std::string, std::string>> map) {
  Loop loop;
  loop.animator = std::make_shared<Animator>(test::greetingsLibrary());
  EXPECT_TRUE(loop.animator->play(0.0, *loop.animator->library().find("ready")).isOk());
  GestureResponderOptions options;
  options.detector = defaultDetectorOptions(p.vocabulary->spec().metric);
  options.clipOfGesture = std::move(map);
  Result<GestureResponder> responder = GestureResponder::create(
      p.vocabulary, JointSet::kinectV1(), loop.animator, TransitionPolicy({}, nullptr), options);
  EXPECT_TRUE(responder.isOk()) << responder.status().describe();
  if (responder) loop.responder.emplace(std::move(*responder));
  return loop;
}

TEST(GestureResponder, StartsTheMappedClipAtTheFrameTheGestureIsRecognised) {
  const Person p = person();
  Loop loop = makeLoop(p, {{"raise", "hurray"}, {"lower", "greeting"}});
  ASSERT_TRUE(loop.responder);
  // Another take: the person, 3 mm of noise, replayed frame by frame at 30 frames/s.
  const SkeletonTrack take =
      test::sampleMotion(test::ArticulatedMotion(9), "take", 400, 0.0, 30.0, 0.003, 8);
  std::vector<GestureResponse> responses;
  for (std::int64_t f = 0; f < take.frameCount(); ++f) {
    std::optional<GestureResponse> response;
    ASSERT_TRUE(loop.responder->push(take.timestamp(f), take.positions(f), take.states(f), response)
                    .isOk());
    if (response) responses.push_back(*response);
  }
  ASSERT_GE(responses.size(), 6U);  // 8 tagged phases after the first full window
  std::array<LayerState, 8> layers{};
  std::size_t onPhase = 0;
  for (const GestureResponse& r : responses) {
    const char* expected = r.gesture == "raise" ? "hurray" : "greeting";
    EXPECT_EQ(loop.animator->library().clip(r.decision.targetClip).name(), expected);
    EXPECT_EQ(r.time, take.timestamp(r.event.frame));  // the decision's own frame
    // Near a tagged phase (the synthetic motion is a sum of sinusoids and passes near one now
    // and then elsewhere).
    const std::int64_t phase = (r.event.matchedFrame - 20) % 40;
    onPhase += phase <= 3 || phase >= 37 ? 1 : 0;
    // The engine adds at most one frame: one frame after the decision the target holds weight.
    const int count = loop.animator->layers(r.time + 1.0 / 30.0, layers);
    bool targetPlays = false;
    for (int i = 0; i < count; ++i) {
      targetPlays =
          targetPlays || (layers[static_cast<std::size_t>(i)].clip == r.decision.targetClip &&
                          layers[static_cast<std::size_t>(i)].normalizedWeight > 0.0F);
    }
    EXPECT_TRUE(targetPlays) << r.gesture << " at " << r.time;
  }
  EXPECT_GE(onPhase, responses.size() * 3 / 4);
  EXPECT_EQ(loop.responder->events().size(), responses.size());
}

TEST(GestureResponder, IsSilentWhileThePersonIsAwayAndRecovers) {
  const Person p = person();
  Loop loop = makeLoop(p, {{"raise", "hurray"}});  // "lower" recognised, starts nothing
  ASSERT_TRUE(loop.responder);
  const SkeletonTrack take =
      test::sampleMotion(test::ArticulatedMotion(9), "take", 400, 0.0, 30.0, 0.003, 8);
  int responses = 0;
  for (std::int64_t f = 0; f < take.frameCount(); ++f) {
    std::optional<GestureResponse> response;
    const bool away = f >= 100 && f < 220;  // four seconds out of view
    const Status pushed =
        away ? loop.responder->pushMissing(take.timestamp(f), response)
             : loop.responder->push(take.timestamp(f), take.positions(f), take.states(f), response);
    ASSERT_TRUE(pushed.isOk());
    if (away) {
      EXPECT_FALSE(response);
      EXPECT_TRUE(std::isnan(loop.responder->scores()[0]));
    }
    if (response) {
      ++responses;
      EXPECT_EQ(response->gesture, "raise");
    }
  }
  bool recognisedAfter = false;
  for (const GestureEvent& event : loop.responder->events()) {
    // Nothing matched while away or before a full window was seen again (an event decided just
    // after the person left matched a window from before).
    EXPECT_FALSE(event.matchedFrame >= 100 && event.matchedFrame < 220 + 44) << event.matchedFrame;
    recognisedAfter = recognisedAfter || event.frame >= 265;
  }
  EXPECT_TRUE(recognisedAfter);
  EXPECT_GE(responses, 2);
  EXPECT_GT(loop.responder->events().size(), static_cast<std::size_t>(responses));
}

TEST(GestureResponder, RefusesMappingsToUnknownGesturesOrClips) {
  const Person p = person();
  auto animator = std::make_shared<Animator>(test::greetingsLibrary());
  GestureResponderOptions options;
  options.clipOfGesture = {{"raise", "cartwheel"}};
  Result<GestureResponder> noClip = GestureResponder::create(
      p.vocabulary, JointSet::kinectV1(), animator, TransitionPolicy({}, nullptr), options);
  ASSERT_FALSE(noClip.isOk());
  EXPECT_NE(noClip.status().message().find("clip 'cartwheel'"), std::string::npos)
      << noClip.status().message();
  options.clipOfGesture = {{"wave", "hurray"}};
  Result<GestureResponder> noGesture = GestureResponder::create(
      p.vocabulary, JointSet::kinectV1(), animator, TransitionPolicy({}, nullptr), options);
  ASSERT_FALSE(noGesture.isOk());
  EXPECT_NE(noGesture.status().message().find("no gesture 'wave'"), std::string::npos);
  // A stream of another skeleton than the vocabulary's.
  options.clipOfGesture = {};
  Result<GestureResponder> otherJoints = GestureResponder::create(
      p.vocabulary, JointSet::kinectV2(), animator, TransitionPolicy({}, nullptr), options);
  ASSERT_FALSE(otherJoints.isOk());
  EXPECT_NE(otherJoints.status().message().find("kinect_v2"), std::string::npos);
}

}  // namespace
}  // namespace segue
