#pragma once
// The transition paper's transition policy (Fig. 1, eqs. 1-3) and the alternatives it is compared
// with.
//
// At a trigger the source is the heaviest playing layer; s = source clip time / source length.
// Policy: s > T (0.6) -> cross-fade, otherwise blend; fade length = target length x (1 - s);
// the blend's target weight comes from the cosine similarity of the two clips, mapped from
// [-1, 1] to [0, 1] as (1 + cos) / 2 and clamped to [minimumBlendWeight, maximumBlendWeight].
// Every constant is a TransitionParameters member.

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include "segue/animation/Animator.h"
#include "segue/animation/ClipSimilarity.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Status.h"

namespace segue {

enum class TransitionMethod : std::uint8_t {
  Policy,           // the paper: cross-fade above the threshold, blend below
  CrossFade,        // always cross-fade (fade length by the paper's rule)
  Blend,            // always blend (weight by similarity, fade length by the rule)
  Spline,           // immediate switch smoothed by a five-knot spline (the motion-graph paper)
  Inertialization,  // immediate switch with a decaying offset (motion matching)
  Immediate,        // play(): the new clip at once
};
const char* toString(TransitionMethod method);
std::optional<TransitionMethod> transitionMethodFromString(std::string_view text);

// What a trigger did.
enum class AppliedTransition : std::uint8_t {
  Start,  // nothing was playing: the clip simply starts
  Immediate,
  CrossFade,
  Blend,
  Spline,
  Inertialization,
};
const char* toString(AppliedTransition applied);

struct TransitionParameters {
  double threshold = parameter_defaults::kPolicyThreshold;  // T: cross-fade when s > T
  // Fade length = max(minimumFadeLength, target length x (1 - s)); a non-negative
  // fixedFadeLength replaces the rule.
  double minimumFadeLength = 0.0;
  double fixedFadeLength = -1.0;
  // Unity stops a clip that plays once at its end, so a blend's source vanishes there while
  // the target holds only part of the weight. True fades every other layer out over the
  // source's remaining time instead; false keeps Unity's behaviour.
  bool fadeSourceOverRemainder = true;
  double minimumBlendWeight = 0.05;
  double maximumBlendWeight = 1.0;
  double splineKnotSpacing = 1.0 / 30.0;  // s; the spline spans four spacings
  double inertializationHalfLife = 0.1;   // s
  Status validate() const;
};

struct TransitionDecision {
  TransitionMethod method = TransitionMethod::Policy;
  AppliedTransition applied = AppliedTransition::Start;
  double time = 0.0;
  int sourceClip = -1;  // -1: nothing was playing
  int targetClip = -1;
  double sourceTime = 0.0;  // the source's clip time at the trigger
  double sourceLength = 0.0;
  double targetLength = 0.0;
  double targetClipTime = 0.0;    // where the target entered (0: its start)
  double normalizedTime = 0.0;    // s, eq. 1
  double remainingTime = 1.0;     // 1 - s, eq. 2
  double fadeLength = 0.0;        // eq. 3 (or the fixed length); 0 for switches
  double similarity = 0.0;        // cosine, source vs target
  double targetWeight = 1.0;      // blend weight (1 for a cross-fade)
  double sourceFadeLength = 0.0;  // blend: how long the other layers take to fade out
};

class TransitionPolicy {
 public:
  // `similarity` may be null: every pair then counts as unrelated (cosine 0, weight 0.5).
  TransitionPolicy(TransitionParameters parameters,
                   std::shared_ptr<const ClipSimilarity> similarity);

  const TransitionParameters& parameters() const { return parameters_; }
  const ClipSimilarity* similarity() const { return similarity_.get(); }

  // The blend weight for a cosine similarity.
  double blendWeight(double cosine) const;
  // The arithmetic of Fig. 1 and eqs. 1-3 for one trigger, without touching an animator.
  TransitionDecision decide(TransitionMethod method, double sourceTime, double sourceLength,
                            double sourceSpeed, double targetLength, double cosine) const;
  // Applies a trigger at `time` to `animator`: finds the source, decides, issues the commands.
  // `target` says how the target plays (speed, wrap, the clip time it enters at: a motion-graph
  // edge enters mid-clip); the fade rule is the paper's either way. A refused trigger leaves
  // the animator as it was.
  Result<TransitionDecision> trigger(Animator& animator, double time, int targetClip,
                                     TransitionMethod method, const PlayOptions& target = {}) const;

 private:
  TransitionParameters parameters_;
  std::shared_ptr<const ClipSimilarity> similarity_;
};

}  // namespace segue
