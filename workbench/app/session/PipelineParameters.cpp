#include "session/PipelineParameters.h"

#include <QStringList>

#include <algorithm>
#include <cmath>
#include <optional>

#include "segue/analysis/ConnectionSmoothing.h"
#include "segue/animation/TransitionPolicy.h"
#include "segue/session/ParameterKeys.h"
#include "segue/session/Session.h"

namespace segue::app {

PipelineParameters::PipelineParameters(QObject* parent) : QObject(parent) {
  specs_ = {
      {.key = QStringLiteral("fit.threshold"),
       .label = tr("Fit accuracy threshold"),
       .unit = tr("m"),
       .tooltip =
           tr("A frame's skeleton fits its person points when their mean distance to "
              "the nearest joint is at most this (the motion-graph paper section 3.1: 0.1 m)."),
       .minimum = 0.02,
       .maximum = 0.5,
       .step = 0.005,
       .defaultValue = parameter_defaults::kFitThreshold,
       .decimals = 3},
      {.key = QStringLiteral("similarity.window"),
       .label = tr("DistMotion window N"),
       .unit = tr("frames"),
       .tooltip =
           tr("Half-length of the motion window of DistMotion (the motion-graph paper eq. 3): 2N "
              "pose distances are averaged."),
       .minimum = 1,
       .maximum = 30,
       .step = 1,
       .defaultValue = parameter_defaults::kSimilarityWindow,
       .decimals = 0},
      {.key = QStringLiteral("transition.threshold"),
       .label = tr("Transition threshold"),
       .unit = tr("m"),
       .tooltip = tr("Frame pairs of two clips with DistMotion below this are transition "
                     "candidates (the motion-graph paper section 3.2)."),
       .minimum = 0.01,
       .maximum = 3.0,
       .step = 0.01,
       .defaultValue = parameter_defaults::kTransitionThreshold,
       .decimals = 2},
      {.key = QStringLiteral("selfloop.threshold"),
       .label = tr("Self-loop threshold"),
       .unit = tr("m"),
       .tooltip = tr("Frame pairs of one clip with DistMotion below this may close a "
                     "self-loop."),
       .minimum = 0.01,
       .maximum = 3.0,
       .step = 0.01,
       .defaultValue = parameter_defaults::kSelfLoopThreshold,
       .decimals = 2},
      {.key = QStringLiteral("selfloop.minLoopSeconds"),
       .label = tr("Minimum loop length"),
       .unit = tr("s"),
       .tooltip = tr("Shortest self-loop accepted: the paper's weight W favours ever shorter "
                     "loops, so a floor is needed."),
       .minimum = 0.1,
       .maximum = 10.0,
       .step = 0.1,
       .defaultValue = parameter_defaults::kSelfLoopMinSeconds,
       .decimals = 1},
      {.key = QString::fromLatin1(parameter_keys::kPolicyThreshold),
       .label = tr("Transition policy T"),
       .unit = tr("of clip"),
       .tooltip =
           tr("The transition paper's policy: a transition triggered when the source has played "
              "more than this fraction s of its clip cross-fades, earlier ones blend. "
              "Also set in the transition preview."),
       .minimum = 0.0,
       .maximum = 1.0,
       .step = 0.05,
       .defaultValue = parameter_defaults::kPolicyThreshold,
       .decimals = 2},
      {.key = QString::fromLatin1(parameter_keys::kSmoothFrames),
       .label = tr("Smoothing frames"),
       .unit = tr("frames"),
       .tooltip = tr(
           "Frames replaced on each side of every connection of an exported walk by "
           "a spline through five frames around it (the motion-graph paper section 3.3); 0 keeps "
           "the plain cut."),
       .minimum = 0,
       .maximum = 15,
       .step = 1,
       .defaultValue = parameter_defaults::kSmoothFrames,
       .decimals = 0},
  };
  for (const ParameterSpec& spec : specs_)
    values_.push_back(spec.defaultValue);
}

const ParameterSpec* PipelineParameters::spec(const QString& key) const {
  for (const ParameterSpec& spec : specs_) {
    if (spec.key == key) return &spec;
  }
  return nullptr;
}

double PipelineParameters::value(const QString& key) const {
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    if (specs_[k].key == key) return values_[k];
  }
  return 0.0;
}

int PipelineParameters::intValue(const QString& key) const {
  return static_cast<int>(std::lround(value(key)));
}

void PipelineParameters::setValue(const QString& key, double value) {
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const ParameterSpec& spec = specs_[k];
    if (spec.key != key) continue;
    double clamped = std::clamp(value, spec.minimum, spec.maximum);
    if (spec.decimals == 0) clamped = std::round(clamped);
    if (clamped == values_[k]) return;
    values_[k] = clamped;
    emit changed(key, clamped);
    return;
  }
}

void PipelineParameters::setFeatures(const FeatureSpec& features) {
  if (features == features_) return;
  features_ = features;
  emit changed(kFeaturesKey, 0.0);
}

void PipelineParameters::setRefine(bool refine) {
  if (refine == refine_) return;
  refine_ = refine;
  emit changed(kRefineKey, refine ? 1.0 : 0.0);
}

void PipelineParameters::load(const ParameterSet& parameters) {
  setRefine(parameters.getBool(parameter_keys::kFitRefine, false));
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const std::string key = specs_[k].key.toStdString();
    setValue(specs_[k].key, parameters.getDouble(key, specs_[k].defaultValue));
  }
  namespace keys = parameter_keys;
  namespace defaults = parameter_defaults;
  auto features =
      FeatureSpec::fromNames(parameters.getStrings(keys::kSimilarityFeatures, {}),
                             parameters.getString(keys::kSimilarityFeatureFrame, "root"));
  QStringList problems;
  if (!features) {
    problems << tr("session parameter %1: %2; the default feature points are used")
                    .arg(QString::fromLatin1(keys::kSimilarityFeatures),
                         QString::fromStdString(features.status().message()));
  }
  const std::string rule = parameters.getString(keys::kSelfLoopRule, defaults::kSelfLoopRule);
  const std::optional<SelfLoopRule> parsedRule = selfLoopRuleFromString(rule);
  if (!parsedRule) {
    problems << tr("session parameter %1: '%2' is neither repetition nor paper; the repetition "
                   "rule is used")
                    .arg(QString::fromLatin1(keys::kSelfLoopRule), QString::fromStdString(rule));
  }
  selfLoopRule_ = parsedRule.value_or(SelfLoopRule::Repetition);
  const double maxPeriod =
      parameters.getDouble(keys::kSelfLoopMaxPeriodSeconds, defaults::kSelfLoopMaxPeriodSeconds);
  if (!(std::isfinite(maxPeriod) && maxPeriod > 0.0)) {
    problems << tr("session parameter %1: %2 is not a positive number of seconds; %3 s is used")
                    .arg(QString::fromLatin1(keys::kSelfLoopMaxPeriodSeconds))
                    .arg(maxPeriod)
                    .arg(defaults::kSelfLoopMaxPeriodSeconds);
  }
  maxPeriodSeconds_ =
      std::isfinite(maxPeriod) && maxPeriod > 0.0 ? maxPeriod : defaults::kSelfLoopMaxPeriodSeconds;
  problems_ = problems.join(QStringLiteral("; "));
  setFeatures(features ? *features : FeatureSpec{});
}

void PipelineParameters::store(ParameterSet& parameters) const {
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const std::string key = specs_[k].key.toStdString();
    if (specs_[k].decimals == 0) {
      parameters.set(key, static_cast<std::int64_t>(std::lround(values_[k])));
    } else {
      parameters.set(key, values_[k]);
    }
  }
  // Written when on (or already there), so that sessions saved without it stay as they were.
  if (refine_ || parameters.contains(parameter_keys::kFitRefine))
    parameters.set(parameter_keys::kFitRefine, refine_);
  parameters.set(parameter_keys::kSimilarityFeatures, features_.landmarkNames());
  parameters.set(parameter_keys::kSimilarityFeatureFrame, std::string(toString(features_.frame)));
  parameters.set(parameter_keys::kSelfLoopRule, std::string(toString(selfLoopRule_)));
  parameters.set(parameter_keys::kSelfLoopMaxPeriodSeconds, maxPeriodSeconds_);
}

}  // namespace segue::app
