#include "segue/animation/TransitionPolicy.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <string>
#include <utility>

namespace segue {
namespace {

constexpr std::array<std::pair<TransitionMethod, const char*>, 6> kMethodNames{{
    {TransitionMethod::Policy, "policy"},
    {TransitionMethod::CrossFade, "crossfade"},
    {TransitionMethod::Blend, "blend"},
    {TransitionMethod::Spline, "spline"},
    {TransitionMethod::Inertialization, "inertialization"},
    {TransitionMethod::Immediate, "immediate"},
}};

bool finiteNonNegative(double value) {
  return std::isfinite(value) && value >= 0.0;
}

}  // namespace

const char* toString(TransitionMethod method) {
  for (const auto& [value, name] : kMethodNames) {
    if (value == method) return name;
  }
  return "policy";
}

std::optional<TransitionMethod> transitionMethodFromString(std::string_view text) {
  for (const auto& [value, name] : kMethodNames) {
    if (text == name) return value;
  }
  return std::nullopt;
}

const char* toString(AppliedTransition applied) {
  switch (applied) {
    case AppliedTransition::Start:
      return "start";
    case AppliedTransition::Immediate:
      return "immediate";
    case AppliedTransition::CrossFade:
      return "crossfade";
    case AppliedTransition::Blend:
      return "blend";
    case AppliedTransition::Spline:
      return "spline";
    case AppliedTransition::Inertialization:
      return "inertialization";
  }
  return "start";
}

Status TransitionParameters::validate() const {
  auto bad = [](const std::string& what) { return Status(StatusCode::InvalidArgument, what); };
  if (!(threshold >= 0.0 && threshold <= 1.0)) {
    return bad("threshold T must be in [0, 1], got " + std::to_string(threshold));
  }
  if (!finiteNonNegative(minimumFadeLength)) return bad("minimum fade length must be >= 0");
  if (!std::isfinite(fixedFadeLength)) return bad("fixed fade length must be finite");
  if (!(minimumBlendWeight >= 0.0 && minimumBlendWeight <= maximumBlendWeight &&
        maximumBlendWeight <= 1.0)) {
    return bad("blend weights need 0 <= minimum <= maximum <= 1");
  }
  if (!(splineKnotSpacing > 0.0) || !std::isfinite(splineKnotSpacing)) {
    return bad("spline knot spacing must be positive");
  }
  if (!(inertializationHalfLife > 0.0) || !std::isfinite(inertializationHalfLife)) {
    return bad("inertialization half-life must be positive");
  }
  return Status::ok();
}

TransitionPolicy::TransitionPolicy(TransitionParameters parameters,
                                   std::shared_ptr<const ClipSimilarity> similarity)
    : parameters_(parameters), similarity_(std::move(similarity)) {
  assert(parameters_.validate().isOk());
}

double TransitionPolicy::blendWeight(double cosine) const {
  const double mapped = 0.5 * (1.0 + std::clamp(cosine, -1.0, 1.0));
  return std::clamp(mapped, parameters_.minimumBlendWeight, parameters_.maximumBlendWeight);
}

TransitionDecision TransitionPolicy::decide(TransitionMethod method, double sourceTime,
                                            double sourceLength, double sourceSpeed,
                                            double targetLength, double cosine) const {
  TransitionDecision decision;
  decision.method = method;
  decision.sourceTime = sourceTime;
  decision.sourceLength = sourceLength;
  decision.targetLength = targetLength;
  decision.similarity = cosine;
  // Eq. 1 and 2: normalised play time and remaining time of the source.
  decision.normalizedTime =
      sourceLength > 0.0 ? std::clamp(sourceTime / sourceLength, 0.0, 1.0) : 1.0;
  decision.remainingTime = 1.0 - decision.normalizedTime;
  // Eq. 3: the target's length times the source's remaining fraction.
  const double ruleLength = parameters_.fixedFadeLength >= 0.0
                                ? parameters_.fixedFadeLength
                                : targetLength * decision.remainingTime;
  const double fadeLength = std::max(parameters_.minimumFadeLength, ruleLength);

  switch (method) {
    case TransitionMethod::Policy:
      decision.applied = decision.normalizedTime > parameters_.threshold
                             ? AppliedTransition::CrossFade
                             : AppliedTransition::Blend;
      break;
    case TransitionMethod::CrossFade:
      decision.applied = AppliedTransition::CrossFade;
      break;
    case TransitionMethod::Blend:
      decision.applied = AppliedTransition::Blend;
      break;
    case TransitionMethod::Spline:
      decision.applied = AppliedTransition::Spline;
      break;
    case TransitionMethod::Inertialization:
      decision.applied = AppliedTransition::Inertialization;
      break;
    case TransitionMethod::Immediate:
      decision.applied = AppliedTransition::Immediate;
      break;
  }
  if (decision.applied == AppliedTransition::CrossFade) {
    decision.fadeLength = fadeLength;
    decision.targetWeight = 1.0;
  } else if (decision.applied == AppliedTransition::Blend) {
    decision.fadeLength = fadeLength;
    decision.targetWeight = blendWeight(cosine);
    decision.sourceFadeLength = parameters_.fadeSourceOverRemainder
                                    ? std::max(0.0, sourceLength - sourceTime) / sourceSpeed
                                    : 0.0;
  } else if (decision.applied == AppliedTransition::Spline) {
    decision.fadeLength = 4.0 * parameters_.splineKnotSpacing;
  }
  return decision;
}

Result<TransitionDecision> TransitionPolicy::trigger(Animator& animator, double time,
                                                     int targetClip, TransitionMethod method,
                                                     const PlayOptions& targetOptions) const {
  const ClipLibrary& library = animator.library();
  if (targetClip < 0 || targetClip >= library.size()) {
    return Status(StatusCode::InvalidArgument,
                  "no clip " + std::to_string(targetClip) + " to transition to");
  }
  if (similarity_ && similarity_->size() != library.size()) {
    return Status(StatusCode::InvalidArgument, "similarity matrix is for another library");
  }
  if (!std::isfinite(time) || time < animator.lastCommandTime()) {
    return Status(StatusCode::InvalidArgument, "trigger at t = " + std::to_string(time) +
                                                   " s comes before the previous command (t = " +
                                                   std::to_string(animator.lastCommandTime()) +
                                                   " s)");
  }
  const Clip& target = library.clip(targetClip);
  const std::optional<LayerState> source = animator.dominantLayer(time);
  if (!source) {
    TransitionDecision start;
    start.method = method;
    start.applied = AppliedTransition::Start;
    start.time = time;
    start.targetClip = targetClip;
    start.targetLength = target.length();
    start.targetClipTime = targetOptions.clipTime;
    SEGUE_RETURN_IF_ERROR(animator.play(time, targetClip, targetOptions));
    return start;
  }

  const Clip& sourceClip = library.clip(source->clip);
  const double cosine = similarity_ ? similarity_->cosine(source->clip, targetClip) : 0.0;
  TransitionDecision decision =
      decide(method, source->clipTime, sourceClip.length(), source->speed, target.length(), cosine);
  decision.time = time;
  decision.sourceClip = source->clip;
  decision.targetClip = targetClip;
  decision.targetClipTime = targetOptions.clipTime;

  switch (decision.applied) {
    case AppliedTransition::CrossFade:
      SEGUE_RETURN_IF_ERROR(
          animator.crossFade(time, targetClip, decision.fadeLength, targetOptions));
      break;
    case AppliedTransition::Blend: {
      // Layers heading for a non-zero weight, the source among them, fade out over the
      // source's remaining time, so that the blend ends on the target alone.
      std::vector<LayerState> others(static_cast<std::size_t>(animator.instanceCount()));
      others.resize(static_cast<std::size_t>(animator.layers(time, others)));
      SEGUE_RETURN_IF_ERROR(animator.blend(time, targetClip, decision.targetWeight,
                                           decision.fadeLength, targetOptions));
      if (parameters_.fadeSourceOverRemainder) {
        for (const LayerState& layer : others) {
          if (layer.targetWeight <= 0.0F) continue;
          // Same time, valid instance and length: cannot be refused.
          const Status faded =
              animator.fadeInstance(time, layer.instance, 0.0, decision.sourceFadeLength);
          assert(faded.isOk());
          (void)faded;
        }
      }
      break;
    }
    case AppliedTransition::Spline:
      SEGUE_RETURN_IF_ERROR(
          animator.splineSwitch(time, targetClip, parameters_.splineKnotSpacing, targetOptions));
      break;
    case AppliedTransition::Inertialization:
      SEGUE_RETURN_IF_ERROR(animator.inertialize(
          time, targetClip, parameters_.inertializationHalfLife, targetOptions));
      break;
    case AppliedTransition::Immediate:
    case AppliedTransition::Start:
      SEGUE_RETURN_IF_ERROR(animator.play(time, targetClip, targetOptions));
      break;
  }
  return decision;
}

}  // namespace segue
