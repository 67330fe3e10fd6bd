#include "segue/animation/TransitionPolicy.h"

#include <gtest/gtest.h>

#include "AnimationFixtures.h"

namespace segue {
namespace {

using test::greetingsLibrary;

constexpr int kReady = 0;
constexpr int kGreeting = 1;
constexpr int kHurray = 2;
constexpr int kHandshake = 3;

TransitionPolicy paperPolicy() {
  return TransitionPolicy(TransitionParameters{}, nullptr);
}

TEST(TransitionPolicy, PaperFigure2CrossFadesAtS086) {
  // Fig. 2: greeting (source) -> handshake (target) at normalised play time 0.86.
  // Source 3 s long, 2.58 s in; target 2.5 s long: fade = 2.5 x (1 - 0.86) = 0.35 s.
  const TransitionDecision d =
      paperPolicy().decide(TransitionMethod::Policy, 2.58, 3.0, 1.0, 2.5, 0.3);
  EXPECT_EQ(d.applied, AppliedTransition::CrossFade);
  EXPECT_NEAR(d.normalizedTime, 0.86, 1e-12);
  EXPECT_NEAR(d.remainingTime, 0.14, 1e-12);
  EXPECT_NEAR(d.fadeLength, 0.35, 1e-12);
  EXPECT_EQ(d.targetWeight, 1.0);
}

TEST(TransitionPolicy, PaperFigure3BlendsAtS057) {
  // Fig. 3: s = 0.57 -> blend; fade = target length x 0.43 = 1.29 s for a 3 s target; the
  // weight comes from the similarity: cosine 0.4 -> (1 + 0.4) / 2 = 0.7.
  const TransitionDecision d =
      paperPolicy().decide(TransitionMethod::Policy, 1.71, 3.0, 1.0, 3.0, 0.4);
  EXPECT_EQ(d.applied, AppliedTransition::Blend);
  EXPECT_NEAR(d.normalizedTime, 0.57, 1e-12);
  EXPECT_NEAR(d.fadeLength, 1.29, 1e-12);
  EXPECT_NEAR(d.targetWeight, 0.7, 1e-12);
  // The source fades out over what was left of it: 3 - 1.71 = 1.29 s.
  EXPECT_NEAR(d.sourceFadeLength, 1.29, 1e-12);
}

TEST(TransitionPolicy, ThresholdIsStrictAndAParameter) {
  EXPECT_EQ(paperPolicy().decide(TransitionMethod::Policy, 1.2, 2.0, 1.0, 2.0, 0.0).applied,
            AppliedTransition::Blend);  // s = 0.6 is not above T = 0.6
  EXPECT_EQ(paperPolicy().decide(TransitionMethod::Policy, 1.202, 2.0, 1.0, 2.0, 0.0).applied,
            AppliedTransition::CrossFade);
  const TransitionPolicy strict(TransitionParameters{.threshold = 0.9}, nullptr);
  EXPECT_EQ(strict.decide(TransitionMethod::Policy, 2.58, 3.0, 1.0, 2.5, 0.0).applied,
            AppliedTransition::Blend);
  // Past the end (a clamped source) s is 1: a cross-fade of length 0.
  const auto late = paperPolicy().decide(TransitionMethod::Policy, 3.0, 3.0, 1.0, 2.5, 0.0);
  EXPECT_EQ(late.applied, AppliedTransition::CrossFade);
  EXPECT_EQ(late.fadeLength, 0.0);
}

TEST(TransitionPolicy, FadeLengthRuleAndOverrides) {
  const TransitionPolicy minimum(TransitionParameters{.minimumFadeLength = 0.5}, nullptr);
  EXPECT_NEAR(minimum.decide(TransitionMethod::CrossFade, 2.9, 3.0, 1.0, 2.0, 0.0).fadeLength, 0.5,
              1e-12);
  const TransitionPolicy fixed(TransitionParameters{.fixedFadeLength = 0.25}, nullptr);
  EXPECT_NEAR(fixed.decide(TransitionMethod::Blend, 0.3, 3.0, 1.0, 2.0, 0.0).fadeLength, 0.25,
              1e-12);
  // Forced methods use the same rule: fade = 2 x (1 - 0.1) = 1.8 s.
  EXPECT_NEAR(paperPolicy().decide(TransitionMethod::CrossFade, 0.3, 3.0, 1.0, 2.0, 0.0).fadeLength,
              1.8, 1e-12);
  EXPECT_EQ(paperPolicy().decide(TransitionMethod::Blend, 2.9, 3.0, 1.0, 2.0, 0.0).applied,
            AppliedTransition::Blend);
  // A source playing at double speed has half the remaining time.
  EXPECT_NEAR(
      paperPolicy().decide(TransitionMethod::Blend, 1.0, 3.0, 2.0, 2.0, 0.0).sourceFadeLength, 1.0,
      1e-12);
}

TEST(TransitionPolicy, BlendWeightFromCosine) {
  const TransitionPolicy policy = paperPolicy();
  EXPECT_DOUBLE_EQ(policy.blendWeight(1.0), 1.0);
  EXPECT_DOUBLE_EQ(policy.blendWeight(0.0), 0.5);
  EXPECT_DOUBLE_EQ(policy.blendWeight(-0.5), 0.25);
  EXPECT_DOUBLE_EQ(policy.blendWeight(-1.0), 0.05);  // clamped to the minimum
  const TransitionPolicy capped(TransitionParameters{.maximumBlendWeight = 0.8}, nullptr);
  EXPECT_DOUBLE_EQ(capped.blendWeight(0.9), 0.8);
}

TEST(TransitionPolicy, ParametersAreValidated) {
  EXPECT_FALSE(TransitionParameters{.threshold = 1.5}.validate().isOk());
  EXPECT_FALSE(TransitionParameters{.threshold = std::nan("")}.validate().isOk());
  EXPECT_FALSE(TransitionParameters{.minimumFadeLength = -1}.validate().isOk());
  const TransitionParameters inverted{.minimumBlendWeight = 0.9, .maximumBlendWeight = 0.5};
  EXPECT_FALSE(inverted.validate().isOk());
  EXPECT_FALSE(TransitionParameters{.splineKnotSpacing = 0}.validate().isOk());
  EXPECT_FALSE(TransitionParameters{.inertializationHalfLife = std::nan("")}.validate().isOk());
  EXPECT_TRUE(TransitionParameters{}.validate().isOk());
}

TEST(TransitionPolicy, TriggerAboveThresholdCrossFadesOnTheAnimator) {
  auto library = greetingsLibrary();
  Animator animator(library);
  const TransitionPolicy policy = paperPolicy();
  ASSERT_TRUE(policy.trigger(animator, 0.0, kGreeting, TransitionMethod::Policy).isOk());
  // Greeting is 3 s long: at t = 2.58 s, s = 0.86. Handshake is 3 s: fade 0.42 s.
  const auto d = policy.trigger(animator, 2.58, kHandshake, TransitionMethod::Policy);
  ASSERT_TRUE(d.isOk()) << d.status().describe();
  EXPECT_EQ(d->applied, AppliedTransition::CrossFade);
  EXPECT_EQ(d->sourceClip, kGreeting);
  EXPECT_NEAR(d->fadeLength, 0.42, 1e-9);
  std::vector<LayerState> layers(4);
  ASSERT_EQ(animator.layers(2.58 + 0.21, layers), 2);
  EXPECT_NEAR(layers[0].normalizedWeight, 0.5F, 1e-5);
  EXPECT_EQ(animator.layers(2.58 + 0.42, layers), 1);
  EXPECT_EQ(layers[0].clip, kHandshake);
}

TEST(TransitionPolicy, TriggerBelowThresholdBlendsAndEndsOnTheTarget) {
  auto library = greetingsLibrary();
  auto similarity =
      std::make_shared<const ClipSimilarity>(ClipSimilarity::compute(*library).value());
  Animator animator(library);
  const TransitionPolicy policy(TransitionParameters{}, similarity);
  ASSERT_TRUE(animator.play(0.0, kGreeting).isOk());
  const auto d = policy.trigger(animator, 1.71, kHurray, TransitionMethod::Policy);
  ASSERT_TRUE(d.isOk());
  EXPECT_EQ(d->applied, AppliedTransition::Blend);
  EXPECT_NEAR(d->similarity, similarity->cosine(kGreeting, kHurray), 1e-12);
  EXPECT_NEAR(d->targetWeight, policy.blendWeight(d->similarity), 1e-12);
  EXPECT_NEAR(d->fadeLength, 2.5 * 0.43, 1e-9);
  // When the target has reached its weight, the source (fading over its remaining 1.29 s) has
  // 1 - fade / 1.29 left; the normalised weights follow.
  std::vector<LayerState> layers(4);
  const double reached = 1.71 + d->fadeLength;
  ASSERT_EQ(animator.layers(reached, layers), 2);
  const auto hurray = layers[0].clip == kHurray ? layers[0] : layers[1];
  const double w = d->targetWeight;
  const double sourceLeft = 1.0 - d->fadeLength / 1.29;
  EXPECT_NEAR(hurray.normalizedWeight, w / (w + sourceLeft), 1e-5);
  // At the source's end only the target is left.
  ASSERT_EQ(animator.layers(3.0, layers), 1);
  EXPECT_EQ(layers[0].clip, kHurray);
}

TEST(TransitionPolicy, InterruptedBlendFadesEveryOldLayer) {
  // greeting -> (blend) hurray, interrupted by handshake before the blend has finished: both
  // greeting and hurray end up faded out; nothing keeps weight for ever.
  auto library = greetingsLibrary();
  Animator animator(library);
  const TransitionPolicy policy = paperPolicy();
  ASSERT_TRUE(animator.play(0.0, kGreeting).isOk());
  ASSERT_TRUE(policy.trigger(animator, 0.6, kHurray, TransitionMethod::Blend).isOk());
  const auto second = policy.trigger(animator, 1.0, kHandshake, TransitionMethod::Blend);
  ASSERT_TRUE(second.isOk());
  EXPECT_EQ(second->sourceClip, kGreeting);  // still the heaviest layer
  std::vector<LayerState> layers(8);
  ASSERT_EQ(animator.layers(1.0 + second->sourceFadeLength + 1e-6, layers), 1);
  EXPECT_EQ(layers[0].clip, kHandshake);
}

TEST(TransitionPolicy, RefusedTriggersChangeNothing) {
  auto library = greetingsLibrary();
  Animator animator(library);
  const TransitionPolicy policy = paperPolicy();
  ASSERT_TRUE(policy.trigger(animator, 1.0, kReady, TransitionMethod::Policy).isOk());
  const int instances = animator.instanceCount();
  EXPECT_FALSE(policy.trigger(animator, 0.5, kHurray, TransitionMethod::Policy).isOk());
  EXPECT_FALSE(policy.trigger(animator, 2.0, 9, TransitionMethod::Policy).isOk());
  EXPECT_FALSE(policy.trigger(animator, std::nan(""), kHurray, TransitionMethod::Policy).isOk());
  EXPECT_EQ(animator.instanceCount(), instances);
  auto wrongSize =
      std::make_shared<const ClipSimilarity>(ClipSimilarity::fromMatrix(1, {1.0}).value());
  const TransitionPolicy mismatched(TransitionParameters{}, wrongSize);
  EXPECT_FALSE(mismatched.trigger(animator, 2.0, kHurray, TransitionMethod::Policy).isOk());
  EXPECT_EQ(animator.instanceCount(), instances);
}

TEST(TransitionPolicy, FirstTriggerStartsTheClip) {
  Animator animator(greetingsLibrary());
  const auto d = paperPolicy().trigger(animator, 0.0, kHurray, TransitionMethod::Policy);
  ASSERT_TRUE(d.isOk());
  EXPECT_EQ(d->applied, AppliedTransition::Start);
  EXPECT_EQ(animator.dominantLayer(0.1)->clip, kHurray);
}

TEST(TransitionPolicy, TargetEntersAtTheGivenClipTime) {
  // A motion-graph edge enters its target mid-clip: handshake at 1.2 s of its 3 s.
  auto library = greetingsLibrary();
  const Clip& handshake = library->clip(kHandshake);
  const int n = library->rig().jointCount();
  for (const TransitionMethod method :
       {TransitionMethod::CrossFade, TransitionMethod::Blend, TransitionMethod::Immediate,
        TransitionMethod::Inertialization, TransitionMethod::Spline}) {
    Animator animator(library);
    ASSERT_TRUE(animator.play(0.0, kGreeting).isOk());
    const auto d =
        paperPolicy().trigger(animator, 1.0, kHandshake, method, PlayOptions{.clipTime = 1.2});
    ASSERT_TRUE(d.isOk()) << toString(method);
    EXPECT_EQ(d->targetClipTime, 1.2);
    // The fade rule is the paper's, from the source's s = 1/3: 3 x (2/3) = 2 s.
    if (method == TransitionMethod::CrossFade) {
      EXPECT_NEAR(d->fadeLength, 2.0, 1e-12);
    }
    std::vector<LayerState> layers(8);
    const int count = animator.layers(1.5, layers);
    bool found = false;
    for (int k = 0; k < count; ++k) {
      if (layers[static_cast<std::size_t>(k)].clip != kHandshake) continue;
      found = true;
      // Half a second after entering at 1.2 s the target is at clip time 1.7 s.
      EXPECT_NEAR(layers[static_cast<std::size_t>(k)].clipTime, 1.7, 1e-9) << toString(method);
    }
    EXPECT_TRUE(found) << toString(method);
  }
  // An immediate switch shows the target's own pose at once: clip time 1.2 + 0.25.
  Animator animator(library);
  ASSERT_TRUE(animator.play(0.0, kGreeting).isOk());
  ASSERT_TRUE(paperPolicy()
                  .trigger(animator, 1.0, kHandshake, TransitionMethod::Immediate,
                           PlayOptions{.clipTime = 1.2})
                  .isOk());
  AnimatorScratch scratch = animator.makeScratch();
  LocalPose played;
  LocalPose expected = LocalPose::identity(n);
  animator.sample(1.25, played, scratch);
  handshake.sample(1.45, expected);
  EXPECT_LT((played.rootTranslation - expected.rootTranslation).norm(), 1e-6F);
  for (int j = 0; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    EXPECT_GT(std::abs(played.localRotations[ju].dot(expected.localRotations[ju])), 1.0F - 1e-6F);
  }
  // A clip that plays once stops at its end, counted from where it entered.
  Animator once(library);
  ASSERT_TRUE(
      once.play(0.0, kHandshake, PlayOptions{.wrap = WrapMode::Once, .clipTime = 2.0}).isOk());
  EXPECT_TRUE(once.dominantLayer(0.9).has_value());
  EXPECT_FALSE(once.dominantLayer(1.1).has_value());
  // Outside the clip, or not a number: refused, nothing changed.
  const int instances = animator.instanceCount();
  EXPECT_FALSE(animator.play(2.0, kHandshake, PlayOptions{.clipTime = 3.5}).isOk());
  EXPECT_FALSE(animator.play(2.0, kHandshake, PlayOptions{.clipTime = -0.1}).isOk());
  EXPECT_FALSE(
      animator.crossFade(2.0, kHandshake, 0.5, PlayOptions{.clipTime = std::nan("")}).isOk());
  EXPECT_EQ(animator.instanceCount(), instances);
}

TEST(ClipSimilarity, CosineWithSquareRoots) {
  const std::vector<float> a{1, 2, 3};
  const std::vector<float> b{2, 4, 6};
  const std::vector<float> c{-1, -2, -3};
  const std::vector<float> d{3, 0, -1};
  EXPECT_NEAR(cosineSimilarity(a, b), 1.0, 1e-12);  // eq. 6 as printed would give 28/(14*56)
  EXPECT_NEAR(cosineSimilarity(a, c), -1.0, 1e-12);
  EXPECT_NEAR(cosineSimilarity(a, d), 0.0, 1e-12);
  EXPECT_EQ(cosineSimilarity(a, std::vector<float>{0, 0, 0}), 0.0);
  const std::vector<float> e{1, 1, 0};
  EXPECT_NEAR(cosineSimilarity(a, e), 3.0 / (std::sqrt(14.0) * std::sqrt(2.0)), 1e-12);
}

TEST(ClipSimilarity, LibraryMatrixIsSymmetricAndScaleInvariant) {
  auto rig = test::sharedRig(JointSet::kinectV1());
  const test::SwingMotion motion{.amplitude = 0.3F, .frequency = 0.7F, .seed = 5};
  test::SwingMotion smaller = motion;
  smaller.amplitude = 0.15F;
  test::SwingMotion other = motion;
  other.seed = 6;
  std::vector<std::shared_ptr<const Clip>> clips{test::swingClip("wave", rig, 2.0, motion),
                                                 test::swingClip("small wave", rig, 2.0, smaller),
                                                 test::swingClip("other", rig, 3.0, other)};
  // A clip that does not move: like nothing.
  std::vector<LocalPose> still(10, LocalPose::identity(rig->jointCount()));
  clips.push_back(std::make_shared<const Clip>(Clip::fromPoses("still", rig, 30.0, still).value()));
  const auto library = ClipLibrary::fromClips(rig, clips).value();
  const auto similarity = ClipSimilarity::compute(library).value();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(similarity.cosine(a, a), 1.0, 1e-9);
    for (int b = 0; b < 4; ++b)
      EXPECT_EQ(similarity.cosine(a, b), similarity.cosine(b, a));
  }
  EXPECT_GT(similarity.cosine(0, 1), 0.95);  // same motion, half the amplitude
  EXPECT_LT(std::abs(similarity.cosine(0, 2)), similarity.cosine(0, 1));
  EXPECT_EQ(similarity.cosine(0, 3), 0.0);
  EXPECT_FALSE(ClipSimilarity::fromMatrix(2, {1, 0.5, 2.0, 1}).isOk());
  EXPECT_FALSE(ClipSimilarityOptions{.states = -1}.validate().isOk());
}

}  // namespace
}  // namespace segue
