#include "segue/animation/Animator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "AnimationFixtures.h"

namespace segue {
namespace {

using test::greetingsLibrary;

constexpr int kReady = 0;
constexpr int kGreeting = 1;
constexpr int kHurray = 2;
constexpr int kHandshake = 3;

float poseDistance(const LocalPose& a, const LocalPose& b) {
  float worst = (a.rootTranslation - b.rootTranslation).norm();
  for (std::size_t j = 0; j < a.localRotations.size(); ++j) {
    worst = std::max(worst, a.localRotations[j].angularDistance(b.localRotations[j]));
  }
  return worst;
}

std::vector<LayerState> layersAt(const Animator& animator, double time) {
  std::vector<LayerState> layers(8);
  layers.resize(static_cast<std::size_t>(animator.layers(time, layers)));
  return layers;
}

TEST(Animator, PlaySamplesTheClipFromItsStart) {
  auto library = greetingsLibrary();
  Animator animator(library);
  ASSERT_TRUE(animator.play(1.0, kGreeting).isOk());
  auto scratch = animator.makeScratch();
  LocalPose pose;
  LocalPose expected;
  for (double t : {1.0, 1.37, 2.5, 3.9}) {
    animator.sample(t, pose, scratch);
    library->clip(kGreeting).sample(t - 1.0, expected);
    EXPECT_LT(poseDistance(pose, expected), 1e-6F) << t;
  }
}

TEST(Animator, ClipSamplingInterpolatesBetweenFrames) {
  auto library = greetingsLibrary();
  const Clip& clip = library->clip(kHurray);
  LocalPose a;
  LocalPose b;
  LocalPose middle;
  clip.sample(10.0 / 30.0, a);
  clip.sample(11.0 / 30.0, b);
  clip.sample(10.5 / 30.0, middle);
  EXPECT_LT((middle.rootTranslation - 0.5F * (a.rootTranslation + b.rootTranslation)).norm(),
            1e-6F);
  for (std::size_t j = 0; j < a.localRotations.size(); ++j) {
    const float half = a.localRotations[j].angularDistance(b.localRotations[j]) / 2;
    EXPECT_NEAR(a.localRotations[j].angularDistance(middle.localRotations[j]), half, 1e-4);
  }
}

TEST(Animator, CrossFadeMovesWeightLinearly) {
  Animator animator(greetingsLibrary());
  ASSERT_TRUE(animator.play(0.0, kReady).isOk());
  ASSERT_TRUE(animator.crossFade(1.0, kHurray, 0.5).isOk());
  auto layers = layersAt(animator, 1.25);
  ASSERT_EQ(layers.size(), 2U);
  EXPECT_NEAR(layers[0].normalizedWeight, 0.5F, 1e-6);
  EXPECT_NEAR(layers[1].normalizedWeight, 0.5F, 1e-6);
  layers = layersAt(animator, 1.4);
  EXPECT_EQ(layers[0].clip, kHurray);
  EXPECT_NEAR(layers[0].normalizedWeight, 0.8F, 1e-5);
  EXPECT_NEAR(layers[0].clipTime, 0.4, 1e-9);  // the target starts at the trigger
  layers = layersAt(animator, 1.5);
  ASSERT_EQ(layers.size(), 1U);
  EXPECT_EQ(layers[0].clip, kHurray);
}

TEST(Animator, WeightsAreNormalised) {
  auto library = greetingsLibrary();
  Animator animator(library);
  ASSERT_TRUE(animator.play(0.0, kReady).isOk());
  ASSERT_TRUE(animator.fadeInstance(0.0, 0, 0.2, 0.0).isOk());
  ASSERT_TRUE(animator.blend(0.0, kGreeting, 0.6, 0.0).isOk());
  const auto layers = layersAt(animator, 0.5);
  ASSERT_EQ(layers.size(), 2U);
  EXPECT_EQ(layers[0].clip, kGreeting);
  EXPECT_FLOAT_EQ(layers[0].weight, 0.6F);
  EXPECT_NEAR(layers[0].normalizedWeight, 0.75F, 1e-6);
  EXPECT_NEAR(layers[1].normalizedWeight, 0.25F, 1e-6);
  // The root is the normalised mix of the two roots.
  auto scratch = animator.makeScratch();
  LocalPose pose, ready, greeting;
  animator.sample(0.5, pose, scratch);
  library->clip(kReady).sample(0.5, ready);
  library->clip(kGreeting).sample(0.5, greeting);
  const Eigen::Vector3f expected = 0.25F * ready.rootTranslation + 0.75F * greeting.rootTranslation;
  EXPECT_LT((pose.rootTranslation - expected).norm(), 1e-6F);
}

// A span shorter than the playing layers gets the heaviest, in order, with weights normalised
// over every layer (as dominantLayer reads the first).
TEST(Animator, AShortLayerSpanHoldsTheHeaviestLayers) {
  Animator animator(greetingsLibrary());
  ASSERT_TRUE(animator.play(0.0, kReady).isOk());
  ASSERT_TRUE(animator.fadeInstance(0.0, 0, 0.2, 0.0).isOk());
  ASSERT_TRUE(animator.blend(0.0, kGreeting, 0.6, 0.0).isOk());
  ASSERT_TRUE(animator.blend(0.0, kHurray, 0.2, 0.0).isOk());
  LayerState heaviest[2];
  ASSERT_EQ(animator.layers(0.5, heaviest), 2);
  EXPECT_EQ(heaviest[0].clip, kGreeting);
  EXPECT_NEAR(heaviest[0].normalizedWeight, 0.6F, 1e-6);
  // A tie (ready and hurray at 0.2): the later instance first.
  EXPECT_EQ(heaviest[1].clip, kHurray);
  EXPECT_NEAR(heaviest[1].normalizedWeight, 0.2F, 1e-6);
  EXPECT_EQ(animator.dominantLayer(0.5)->clip, kGreeting);
}

// Options a user gave are checked: a bad one is an error naming it, not an assertion.
TEST(Animator, CreateRefusesBadOptionsAndAMissingLibrary) {
  const auto made = Animator::create(greetingsLibrary(), {.maxLayers = 3});
  ASSERT_TRUE(made.isOk()) << made.status().describe();
  EXPECT_EQ(made->options().maxLayers, 3);
  const auto fewLayers = Animator::create(greetingsLibrary(), {.maxLayers = 1});
  ASSERT_FALSE(fewLayers.isOk());
  EXPECT_EQ(fewLayers.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(fewLayers.status().message().find("maxLayers"), std::string::npos);
  const auto badStep = Animator::create(greetingsLibrary(), {.velocityStep = 0.0});
  EXPECT_NE(badStep.status().message().find("velocityStep"), std::string::npos);
  const auto noLibrary = Animator::create(nullptr);
  EXPECT_NE(noLibrary.status().message().find("clip library"), std::string::npos);
}

TEST(Animator, BlendLeavesOtherLayersAlone) {
  Animator animator(greetingsLibrary());
  ASSERT_TRUE(animator.play(0.0, kReady).isOk());
  ASSERT_TRUE(animator.blend(0.5, kHandshake, 0.5, 1.0).isOk());
  const auto layers = layersAt(animator, 1.0);
  ASSERT_EQ(layers.size(), 2U);
  EXPECT_FLOAT_EQ(layers[0].weight, 1.0F);  // ready untouched
  EXPECT_NEAR(layers[1].weight, 0.25F, 1e-6);
  EXPECT_NEAR(layers[1].normalizedWeight, 0.25F / 1.25F, 1e-6);
}

TEST(Animator, InterruptingATransitionContinuesFromTheCurrentWeights) {
  // A -> B cross-fade over 1 s, interrupted halfway by a cross-fade to C over 1 s: A and B fade
  // out from where they are (0.5 each), C fades in, and the pose does not jump.
  auto library = greetingsLibrary();
  Animator animator(library);
  ASSERT_TRUE(animator.play(0.0, kReady).isOk());
  ASSERT_TRUE(animator.crossFade(1.0, kGreeting, 1.0).isOk());
  auto scratch = animator.makeScratch();
  LocalPose before;
  animator.sample(1.5, before, scratch);
  ASSERT_TRUE(animator.crossFade(1.5, kHurray, 1.0).isOk());
  LocalPose after;
  animator.sample(1.5, after, scratch);
  EXPECT_LT(poseDistance(before, after), 1e-6F);

  auto layers = layersAt(animator, 2.0);
  ASSERT_EQ(layers.size(), 3U);
  EXPECT_EQ(layers[0].clip, kHurray);
  EXPECT_NEAR(layers[0].normalizedWeight, 0.5F, 1e-5);
  EXPECT_NEAR(layers[1].normalizedWeight, 0.25F, 1e-5);
  EXPECT_NEAR(layers[2].normalizedWeight, 0.25F, 1e-5);
  // Every layer keeps playing through the interrupt: the greeting is 1 s in at t = 2.
  const auto greeting = std::find_if(layers.begin(), layers.end(),
                                     [](const LayerState& l) { return l.clip == kGreeting; });
  ASSERT_NE(greeting, layers.end());
  EXPECT_NEAR(greeting->clipTime, 1.0, 1e-9);
  layers = layersAt(animator, 2.5);
  ASSERT_EQ(layers.size(), 1U);
  EXPECT_EQ(layers[0].clip, kHurray);
}

TEST(Animator, RotationBlendKeepsBonesPositionBlendShortensThem) {
  // Two poses far apart: blending joint positions cuts corners, blending rotations does not.
  auto library = greetingsLibrary();
  const Rig& rig = library->rig();
  float rotationError = 0.0F;
  float positionError = 0.0F;
  for (PoseSpace space : {PoseSpace::LocalRotations, PoseSpace::Positions}) {
    Animator animator(library, {.poseSpace = space});
    ASSERT_TRUE(animator.play(0.0, kReady).isOk());
    ASSERT_TRUE(animator.crossFade(0.2, kHurray, 1.0).isOk());
    auto scratch = animator.makeScratch();
    std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(rig.jointCount()));
    float worst = 0.0F;
    for (double t = 0.0; t < 2.0; t += 0.05) {
      animator.samplePositions(t, positions, scratch);
      worst = std::max(worst, rig.maxBoneLengthError(positions));
    }
    (space == PoseSpace::LocalRotations ? rotationError : positionError) = worst;
  }
  EXPECT_LT(rotationError, 1e-5F);
  EXPECT_GT(positionError, 0.01F);  // centimetres of shortening mid-fade
}

TEST(Animator, NlerpAndSlerpAgreeHalfwayBetweenTwoLayers) {
  auto library = greetingsLibrary();
  LocalPose results[2];
  int k = 0;
  for (RotationBlend mode : {RotationBlend::Nlerp, RotationBlend::Slerp}) {
    Animator animator(library, {.rotationBlend = mode});
    ASSERT_TRUE(animator.play(0.0, kGreeting).isOk());
    ASSERT_TRUE(animator.crossFade(0.3, kHurray, 1.0).isOk());
    auto scratch = animator.makeScratch();
    animator.sample(0.8, results[k++], scratch);
  }
  EXPECT_LT(poseDistance(results[0], results[1]), 1e-5F);
}

TEST(Animator, WrapModes) {
  auto library = greetingsLibrary();
  const double length = library->clip(kHurray).length();  // 2.5 s
  for (WrapMode wrap : {WrapMode::Once, WrapMode::Loop, WrapMode::Clamp}) {
    Animator animator(library);
    ASSERT_TRUE(animator.play(0.0, kHurray, {.wrap = wrap}).isOk());
    const auto dominant = animator.dominantLayer(length + 0.5);
    LocalPose pose, end, wrapped;
    auto scratch = animator.makeScratch();
    animator.sample(length + 0.5, pose, scratch);
    library->clip(kHurray).sampleClamped(length, end);
    library->clip(kHurray).sampleClamped(0.5, wrapped);
    if (wrap == WrapMode::Once) {
      EXPECT_FALSE(dominant.has_value());         // stopped at its end ...
      EXPECT_LT(poseDistance(pose, end), 1e-6F);  // ... and the last pose stays
    } else if (wrap == WrapMode::Loop) {
      ASSERT_TRUE(dominant.has_value());
      EXPECT_NEAR(dominant->clipTime, 0.5, 1e-9);
      EXPECT_LT(poseDistance(pose, wrapped), 1e-5F);
    } else {
      ASSERT_TRUE(dominant.has_value());
      EXPECT_NEAR(dominant->clipTime, length, 1e-12);
      EXPECT_LT(poseDistance(pose, end), 1e-6F);
    }
  }
}

TEST(Animator, SpeedScalesClipTime) {
  Animator animator(greetingsLibrary());
  ASSERT_TRUE(animator.play(0.0, kGreeting, {.speed = 2.0}).isOk());
  EXPECT_NEAR(animator.dominantLayer(0.6)->clipTime, 1.2, 1e-12);
}

TEST(Animator, LayerLimitDropsTheLightestLayer) {
  Animator animator(greetingsLibrary(), {.maxLayers = 3});
  ASSERT_TRUE(animator.play(0.0, kReady).isOk());
  for (int i = 1; i <= 6; ++i) {
    ASSERT_TRUE(animator.crossFade(0.1 * i, i % 4, 5.0).isOk());
    EXPECT_LE(layersAt(animator, 0.1 * i + 0.01).size(), 3U);
  }
}

TEST(Animator, RefusedCommandsChangeNothing) {
  auto library = greetingsLibrary();
  Animator animator(library);
  ASSERT_TRUE(animator.play(1.0, kReady).isOk());
  const int instances = animator.instanceCount();
  auto expectRefused = [&](const Status& status, const char* fragment) {
    EXPECT_EQ(status.code(), StatusCode::InvalidArgument);
    EXPECT_NE(status.message().find(fragment), std::string::npos) << status.message();
    EXPECT_EQ(animator.instanceCount(), instances);
    EXPECT_EQ(animator.lastCommandTime(), 1.0);
  };
  expectRefused(animator.crossFade(0.5, kHurray, 0.3), "time order");
  expectRefused(animator.blend(2.0, kHurray, std::nan(""), 0.3), "weight");
  expectRefused(animator.blend(2.0, kHurray, 1.5, 0.3), "weight");
  expectRefused(animator.crossFade(2.0, kHurray, -1.0), "fade length");
  expectRefused(animator.crossFade(2.0, kHurray, std::nan("")), "fade length");
  expectRefused(animator.crossFade(2.0, 7, 0.3), "no clip");
  expectRefused(animator.play(std::nan(""), kHurray), "not finite");
  expectRefused(animator.play(2.0, kHurray, {.speed = 0.0}), "speed");
  expectRefused(animator.inertialize(2.0, kHurray, 0.0), "half-life");
  expectRefused(animator.splineSwitch(2.0, kHurray, -0.1), "knot spacing");
  Animator positions(library, {.poseSpace = PoseSpace::Positions});
  ASSERT_TRUE(positions.play(0.0, kReady).isOk());
  EXPECT_FALSE(positions.inertialize(1.0, kHurray, 0.1).isOk());
  EXPECT_FALSE(positions.splineSwitch(1.0, kHurray, 0.03).isOk());
}

TEST(Inertialization, HalfLifeHalvesAnOffsetStartedAtRest) {
  const Eigen::Vector3f x0(0.3F, -0.2F, 0.1F);
  EXPECT_LT((decayOffset(x0, Eigen::Vector3f::Zero(), 0.2, 0.2) - 0.5F * x0).norm(), 1e-6F);
  EXPECT_LT((decayOffset(x0, Eigen::Vector3f::Zero(), 0.2, 0.0) - x0).norm(), 1e-7F);
  // Decays monotonically toward zero without overshoot (critically damped).
  float previous = x0.norm();
  for (double t = 0.01; t < 3.0; t += 0.01) {
    const float now = decayOffset(x0, Eigen::Vector3f::Zero(), 0.2, t).norm();
    EXPECT_LE(now, previous + 1e-7F);
    previous = now;
  }
  EXPECT_LT(previous, 1e-5F * x0.norm());
  // The initial velocity is honoured: d/dt at 0 equals v0.
  const Eigen::Vector3f v0(1.0F, 0.0F, -2.0F);
  const double h = 1e-4;
  const Eigen::Vector3f slope =
      (decayOffset(x0, v0, 0.2, h) - decayOffset(x0, v0, 0.2, 0.0)) / static_cast<float>(h);
  EXPECT_LT((slope - v0).norm(), 0.02F);
}

// Largest jump of joint position and joint velocity across a switch at `tc` (velocities by
// one-sided differences of `h` on either side).
struct SeamJump {
  float position = 0.0F;
  float velocity = 0.0F;
};

template <typename Switch>
SeamJump jumpAcrossSwitch(Animator& animator, double tc, Switch&& doSwitch) {
  const double h = 1e-3;
  auto scratch = animator.makeScratch();
  const auto n = static_cast<std::size_t>(animator.rig().jointCount());
  std::vector<Eigen::Vector3f> before(n), beforeStep(n), after(n), afterStep(n);
  animator.samplePositions(tc, before, scratch);
  animator.samplePositions(tc - h, beforeStep, scratch);
  EXPECT_TRUE(doSwitch().isOk());
  animator.samplePositions(tc, after, scratch);
  animator.samplePositions(tc + h, afterStep, scratch);
  SeamJump jump;
  for (std::size_t j = 0; j < n; ++j) {
    jump.position = std::max(jump.position, (after[j] - before[j]).norm());
    const Eigen::Vector3f v0 = (before[j] - beforeStep[j]) / static_cast<float>(h);
    const Eigen::Vector3f v1 = (afterStep[j] - after[j]) / static_cast<float>(h);
    jump.velocity = std::max(jump.velocity, (v1 - v0).norm());
  }
  return jump;
}

TEST(Inertialization, ContinuousAtTheSwitchAndDecaysToTheTarget) {
  auto library = greetingsLibrary();
  const Rig& rig = library->rig();
  const double tc = 1.3;
  const double halfLife = 0.15;

  Animator immediate(library);
  ASSERT_TRUE(immediate.play(0.0, kGreeting).isOk());
  const SeamJump pop =
      jumpAcrossSwitch(immediate, tc, [&] { return immediate.play(tc, kHandshake); });
  EXPECT_GT(pop.position, 0.1F);  // the clips are far apart here: a plain switch pops

  Animator animator(library);
  ASSERT_TRUE(animator.play(0.0, kGreeting).isOk());
  const SeamJump jump = jumpAcrossSwitch(
      animator, tc, [&] { return animator.inertialize(tc, kHandshake, halfLife); });
  EXPECT_LT(jump.position, 1e-5F);  // the switch is invisible ...
  EXPECT_LT(jump.velocity, 0.1F);   // ... and joints keep their velocity (m/s) through it

  // After ten half-lives the pose is the new clip's.
  auto scratch = animator.makeScratch();
  LocalPose pose, target;
  animator.sample(tc + 10 * halfLife, pose, scratch);
  library->clip(kHandshake).sample(10 * halfLife, target);
  EXPECT_LT(poseDistance(pose, target), 2e-3F);
  animator.sample(tc + 30 * halfLife, pose, scratch);
  library->clip(kHandshake).sample(30 * halfLife, target);
  EXPECT_LT(poseDistance(pose, target), 1e-6F);
  // Bones keep their lengths throughout.
  std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(rig.jointCount()));
  for (double t = tc; t < tc + 1.0; t += 0.05) {
    animator.samplePositions(t, positions, scratch);
    EXPECT_LT(rig.maxBoneLengthError(positions), 1e-5F);
  }
}

TEST(Inertialization, ASwitchAtTheVeryStartSeesNoPhantomVelocity) {
  // Before the first clip starts there is nothing to have moved from: the switch measures the
  // first clip standing still, not a jump from the origin.
  auto library = greetingsLibrary();
  Animator animator(library);
  ASSERT_TRUE(animator.play(0.0, kGreeting).isOk());
  const SeamJump jump =
      jumpAcrossSwitch(animator, 0.0, [&] { return animator.inertialize(0.0, kHandshake, 0.1); });
  EXPECT_LT(jump.position, 1e-5F);
  EXPECT_LT(jump.velocity, 2.0F);  // the clips' own speeds, not metres per millisecond
}

TEST(Inertialization, InterruptingAnInertializationStaysContinuous) {
  auto library = greetingsLibrary();
  Animator animator(library);
  ASSERT_TRUE(animator.play(0.0, kGreeting).isOk());
  ASSERT_TRUE(animator.inertialize(1.0, kHandshake, 0.2).isOk());
  const SeamJump jump =
      jumpAcrossSwitch(animator, 1.1, [&] { return animator.inertialize(1.1, kHurray, 0.2); });
  EXPECT_LT(jump.position, 1e-5F);
  EXPECT_LT(jump.velocity, 0.15F);
}

TEST(SplineSwitch, StartsOnThePreviousPoseAndEndsOnTheTarget) {
  auto library = greetingsLibrary();
  Animator animator(library);
  ASSERT_TRUE(animator.play(0.0, kHurray).isOk());
  auto scratch = animator.makeScratch();
  LocalPose before, after, end, target;
  const double tc = 0.9;
  const double spacing = 1.0 / 30.0;
  animator.sample(tc, before, scratch);
  ASSERT_TRUE(animator.splineSwitch(tc, kGreeting, spacing).isOk());
  animator.sample(tc, after, scratch);
  EXPECT_LT(poseDistance(before, after), 1e-5F);
  animator.sample(tc + 4 * spacing, end, scratch);
  library->clip(kGreeting).sample(4 * spacing, target);
  EXPECT_LT(poseDistance(end, target), 1e-5F);
}

TEST(Clip, NeedsAPositiveLength) {
  auto rig = test::sharedRig(JointSet::kinectV1());
  std::vector<LocalPose> one{LocalPose::identity(rig->jointCount())};
  const auto clip = Clip::fromPoses("still", rig, 30.0, one);
  ASSERT_FALSE(clip.isOk());
  EXPECT_NE(clip.status().message().find("at least 2"), std::string::npos);
  std::vector<LocalPose> two(2, LocalPose::identity(rig->jointCount()));
  EXPECT_FALSE(Clip::fromPoses("bad fps", rig, 0.0, two).isOk());
  two[1].localRotations[3].coeffs().setConstant(NAN);
  EXPECT_FALSE(Clip::fromPoses("nan", rig, 30.0, two).isOk());
}

}  // namespace
}  // namespace segue
