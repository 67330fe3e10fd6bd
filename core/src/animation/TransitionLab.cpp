#include "segue/animation/TransitionLab.h"
#include "segue/util/AtomicFile.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "segue/animation/TransitionScript.h"
#include "segue/util/NumberText.h"

namespace segue {
namespace {

using nlohmann::json;

constexpr LabMetric kMetrics[kLabMetricCount] = {
    LabMetric::Bounce,      LabMetric::JerkEnergy,      LabMetric::BoneLengthError,
    LabMetric::FootSliding, LabMetric::NaturalnessMean, LabMetric::NaturalnessMax};

// Differences below these are noise (float rounding of positions, a tenth of a millimetre of
// foot travel), not one method beating another.
double metricTolerance(LabMetric metric) {
  switch (metric) {
    case LabMetric::Bounce:
      return 1e-4;  // m/s
    case LabMetric::JerkEnergy:
      return 1e-3;  // m^2/s^5
    case LabMetric::BoneLengthError:
      return 1e-5;  // m
    case LabMetric::FootSliding:
      return 1e-4;  // m
    case LabMetric::NaturalnessMean:
    case LabMetric::NaturalnessMax:
      return 1e-5;  // m
  }
  return 0.0;
}

int findVariant(const std::vector<LabVariant>& variants, TransitionMethod method) {
  for (std::size_t v = 0; v < variants.size(); ++v) {
    if (variants[v].method == method && variants[v].space == PoseSpace::LocalRotations) {
      return static_cast<int>(v);
    }
  }
  return -1;
}

// One (pair, s, variant) case: the source from its start, the trigger at s x its length, the
// window sampled and measured.
Result<LabRow> runCase(const std::shared_ptr<const ClipLibrary>& library,
                       const TransitionPolicy& policy, const LabVariant& variant, int source,
                       int target, double s, double windowLength, double rate,
                       const ArtifactParameters& artifacts, const FootContact& feet,
                       const PoseDatabase& database) {
  Animator animator(library, AnimatorOptions{.poseSpace = variant.space});
  SEGUE_RETURN_IF_ERROR(animator.play(0.0, source, PlayOptions{.wrap = WrapMode::Clamp}));
  const double trigger = s * library->clip(source).length();
  auto decision = policy.trigger(animator, trigger, target, variant.method);
  if (!decision.isOk()) return decision.status();

  const double start = std::max(0.0, trigger - artifacts.preWindow);
  const double end = trigger + windowLength;
  const auto samples = static_cast<std::size_t>(std::floor((end - start) * rate + 1e-9)) + 1;
  const auto n = static_cast<std::size_t>(library->rig().jointCount());
  std::vector<double> times(samples);
  std::vector<Eigen::Vector3f> positions(samples * n);
  AnimatorScratch scratch = animator.makeScratch();
  for (std::size_t k = 0; k < samples; ++k) {
    times[k] = start + static_cast<double>(k) / rate;
    animator.samplePositions(times[k], std::span<Eigen::Vector3f>(positions.data() + k * n, n),
                             scratch);
  }
  LabRow row;
  row.source = source;
  row.target = target;
  row.decision = *decision;
  row.metrics = measureArtifacts(positions, rate, start, library->rig(),
                                 plantedFlags(*library, feet, *decision, times), feet, database);
  return row;
}

}  // namespace

std::vector<LabCrossover> labCrossovers(const TransitionLabResult& result) {
  const int crossFade = findVariant(result.variants, TransitionMethod::CrossFade);
  const int blend = findVariant(result.variants, TransitionMethod::Blend);
  std::vector<LabCrossover> out;
  if (crossFade < 0 || blend < 0) return out;
  const int count = static_cast<int>(result.fractions.size());
  for (LabMetric metric : kMetrics) {
    LabCrossover crossover;
    crossover.metric = metric;
    crossover.tolerance = metricTolerance(metric);
    crossover.compared = count;
    std::vector<int> verdict(
        static_cast<std::size_t>(count));  // 1 cross-fade better, 0 tie, -1 worse
    for (int f = 0; f < count; ++f) {
      const double a = result.mean(crossFade, f, metric);
      const double b = result.mean(blend, f, metric);
      const double tolerance =
          std::max(1e-9 * std::max(std::abs(a), std::abs(b)), metricTolerance(metric));
      verdict[static_cast<std::size_t>(f)] = a < b - tolerance ? 1 : (a > b + tolerance ? -1 : 0);
      crossover.crossFadeWins += verdict[static_cast<std::size_t>(f)] == 1 ? 1 : 0;
    }
    // Walk back from s = 1 while cross-fade is not worse; the run must hold a win.
    int first = count;
    bool won = false;
    for (int f = count - 1; f >= 0 && verdict[static_cast<std::size_t>(f)] >= 0; --f) {
      first = f;
      won = won || verdict[static_cast<std::size_t>(f)] == 1;
    }
    for (int f = count - 1; f >= 0; --f) {
      if (verdict[static_cast<std::size_t>(f)] < 0) {
        crossover.lastBlendWin = result.fractions[static_cast<std::size_t>(f)];
        break;
      }
    }
    if (won) {
      // The run starts at its first win, not at ties before it.
      while (verdict[static_cast<std::size_t>(first)] == 0)
        ++first;
      crossover.s = result.fractions[static_cast<std::size_t>(first)];
    }
    out.push_back(crossover);
  }
  return out;
}

std::vector<LabVariant> defaultLabVariants() {
  using M = TransitionMethod;
  return {{"immediate", M::Immediate},
          {"crossfade", M::CrossFade},
          {"blend", M::Blend},
          {"policy", M::Policy},
          {"spline", M::Spline},
          {"inertialization", M::Inertialization},
          {"crossfade-positions", M::CrossFade, PoseSpace::Positions},
          {"blend-positions", M::Blend, PoseSpace::Positions},
          {"policy-positions", M::Policy, PoseSpace::Positions}};
}

const char* toString(LabMetric metric) {
  switch (metric) {
    case LabMetric::Bounce:
      return "bounce";
    case LabMetric::JerkEnergy:
      return "jerkEnergy";
    case LabMetric::BoneLengthError:
      return "boneLengthError";
    case LabMetric::FootSliding:
      return "footSliding";
    case LabMetric::NaturalnessMean:
      return "naturalnessMean";
    case LabMetric::NaturalnessMax:
      return "naturalnessMax";
  }
  return "bounce";
}

const char* unitOf(LabMetric metric) {
  switch (metric) {
    case LabMetric::Bounce:
      return "m/s";
    case LabMetric::JerkEnergy:
      return "m^2/s^5";
    default:
      return "m";
  }
}

double metricValue(const ArtifactMetrics& metrics, LabMetric metric) {
  switch (metric) {
    case LabMetric::Bounce:
      return metrics.bounce;
    case LabMetric::JerkEnergy:
      return metrics.jerkEnergy;
    case LabMetric::BoneLengthError:
      return metrics.boneLengthError;
    case LabMetric::FootSliding:
      return metrics.footSliding;
    case LabMetric::NaturalnessMean:
      return metrics.naturalnessMean;
    case LabMetric::NaturalnessMax:
      return metrics.naturalnessMax;
  }
  return 0.0;
}

std::vector<double> TransitionLabParameters::fractions() const {
  if (!triggerFractions.empty()) return triggerFractions;
  std::vector<double> values;
  for (int i = 0; i <= 20; ++i)
    values.push_back(i / 20.0);
  return values;
}

Status TransitionLabParameters::validate() const {
  SEGUE_RETURN_IF_ERROR(transition.validate());
  SEGUE_RETURN_IF_ERROR(artifacts.validate());
  const std::vector<double> values = fractions();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(values[i] >= 0.0 && values[i] <= 1.0)) {
      return Status(StatusCode::InvalidArgument, "trigger fractions must lie in [0, 1]");
    }
    if (i > 0 && !(values[i] > values[i - 1])) {
      return Status(StatusCode::InvalidArgument, "trigger fractions must increase");
    }
  }
  if (variants.empty())
    return Status(StatusCode::InvalidArgument, "the lab needs at least one method");
  std::set<std::string> names;
  for (const LabVariant& variant : variants) {
    if (!names.insert(variant.name).second) {
      return Status(StatusCode::InvalidArgument, "method '" + variant.name + "' is listed twice");
    }
    if (variant.space == PoseSpace::Positions &&
        (variant.method == TransitionMethod::Spline ||
         variant.method == TransitionMethod::Inertialization)) {
      return Status(StatusCode::InvalidArgument,
                    "'" + variant.name + "': that method works on local rotations");
    }
  }
  if (!(sampleRate >= 0.0) || !std::isfinite(sampleRate)) {
    return Status(StatusCode::InvalidArgument, "sample rate must be >= 0 (0: the clips' own)");
  }
  return Status::ok();
}

Result<TransitionLabResult> runTransitionLab(std::shared_ptr<const ClipLibrary> library,
                                             std::shared_ptr<const ClipSimilarity> similarity,
                                             const TransitionLabParameters& parameters,
                                             const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(parameters.validate());
  if (library->size() < 2)
    return Status(StatusCode::InvalidArgument, "the lab needs at least two clips");
  TransitionLabResult result;
  for (int c = 0; c < library->size(); ++c)
    result.clips.push_back(library->clip(c).name());
  result.fractions = parameters.fractions();
  result.variants = parameters.variants;

  const TransitionPolicy policy(parameters.transition, similarity);
  const PoseDatabase database(*library);
  const FootContact feet(*library, parameters.artifacts);
  struct Case {
    int source, target, fraction;
  };
  std::vector<Case> cases;
  for (int a = 0; a < library->size(); ++a) {
    for (int b = 0; b < library->size(); ++b) {
      if (a == b) continue;
      for (int f = 0; f < static_cast<int>(result.fractions.size()); ++f)
        cases.push_back({a, b, f});
    }
  }
  const std::size_t variants = parameters.variants.size();
  result.rows.resize(cases.size() * variants);
  std::vector<Status> failures(cases.size());
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> cancelled{false};

#pragma omp parallel for schedule(dynamic)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(cases.size()); ++i) {
    if (cancelled.load(std::memory_order_relaxed)) continue;
    const Case& c = cases[static_cast<std::size_t>(i)];
    const double s = result.fractions[static_cast<std::size_t>(c.fraction)];
    const Clip& source = library->clip(c.source);
    const Clip& target = library->clip(c.target);
    // One window for every method at this (pair, s): the longest of their transitions.
    double longest = 0.0;
    for (const LabVariant& variant : parameters.variants) {
      const TransitionDecision d =
          policy.decide(variant.method, s * source.length(), source.length(), 1.0, target.length(),
                        similarity ? similarity->cosine(c.source, c.target) : 0.0);
      longest = std::max(longest, transitionLength(d, parameters.transition, parameters.artifacts));
    }
    const double window = longest + parameters.artifacts.postMargin;
    const double rate = parameters.sampleRate > 0.0 ? parameters.sampleRate : source.fps();
    for (std::size_t v = 0; v < variants; ++v) {
      auto row = runCase(library, policy, parameters.variants[v], c.source, c.target, s, window,
                         rate, parameters.artifacts, feet, database);
      if (!row.isOk()) {
        failures[static_cast<std::size_t>(i)] = row.status();
        break;
      }
      row->fraction = c.fraction;
      row->variant = static_cast<int>(v);
      result.rows[static_cast<std::size_t>(i) * variants + v] = std::move(row).value();
    }
    const std::int64_t finished = ++done;
#pragma omp critical(segue_lab_progress)
    {
      progress.report(static_cast<double>(finished) / static_cast<double>(cases.size()),
                      "transition lab: case " + std::to_string(finished) + " of " +
                          std::to_string(cases.size()));
      if (progress.cancelled()) cancelled.store(true, std::memory_order_relaxed);
    }
  }
  if (cancelled.load()) return Status(StatusCode::Cancelled, "transition lab cancelled");
  for (const Status& failure : failures) {
    if (!failure.isOk()) return failure;
  }

  // Means over the ordered pairs.
  const std::size_t fractions = result.fractions.size();
  result.means.assign(variants * fractions * kLabMetricCount, 0.0);
  std::vector<int> counts(variants * fractions, 0);
  for (const LabRow& row : result.rows) {
    const std::size_t slot =
        static_cast<std::size_t>(row.variant) * fractions + static_cast<std::size_t>(row.fraction);
    ++counts[slot];
    for (int m = 0; m < kLabMetricCount; ++m) {
      result.means[slot * kLabMetricCount + static_cast<std::size_t>(m)] +=
          metricValue(row.metrics, kMetrics[m]);
    }
  }
  for (std::size_t slot = 0; slot < counts.size(); ++slot) {
    for (int m = 0; m < kLabMetricCount; ++m) {
      result.means[slot * kLabMetricCount + static_cast<std::size_t>(m)] /=
          std::max(1, counts[slot]);
    }
  }
  result.crossovers = labCrossovers(result);
  return result;
}

std::string formatLabTable(const TransitionLabResult& result) {
  std::string text =
      "source,target,s,method,pose_space,applied,fade_length,target_weight,similarity,window_start,"
      "window_end,samples";
  for (LabMetric metric : kMetrics)
    text += std::string(",") + toString(metric);
  text += ",planted_samples\n";
  for (const LabRow& row : result.rows) {
    const LabVariant& variant = result.variants[static_cast<std::size_t>(row.variant)];
    text += result.clips[static_cast<std::size_t>(row.source)] + "," +
            result.clips[static_cast<std::size_t>(row.target)] + ",";
    detail::appendFixed(text, result.fractions[static_cast<std::size_t>(row.fraction)], 4);
    text +=
        "," + variant.name + "," + toString(variant.space) + "," + toString(row.decision.applied);
    for (double value : {row.decision.fadeLength, row.decision.targetWeight,
                         row.decision.similarity, row.metrics.windowStart, row.metrics.windowEnd}) {
      text += ',';
      detail::appendFixed(text, value, 6);
    }
    text += "," + std::to_string(row.metrics.samples);
    for (LabMetric metric : kMetrics) {
      text += ',';
      detail::appendFixed(text, metricValue(row.metrics, metric), 9);
    }
    text += "," + std::to_string(row.metrics.plantedSamples) + "\n";
  }
  return text;
}

std::string formatLabSummary(const TransitionLabResult& result) {
  std::string text = "s,method";
  for (LabMetric metric : kMetrics)
    text += std::string(",") + toString(metric);
  text += '\n';
  for (std::size_t v = 0; v < result.variants.size(); ++v) {
    for (std::size_t f = 0; f < result.fractions.size(); ++f) {
      detail::appendFixed(text, result.fractions[f], 4);
      text += "," + result.variants[v].name;
      for (LabMetric metric : kMetrics) {
        text += ',';
        detail::appendFixed(text, result.mean(static_cast<int>(v), static_cast<int>(f), metric), 9);
      }
      text += '\n';
    }
  }
  return text;
}

std::string formatLabJson(const TransitionLabResult& result,
                          const TransitionLabParameters& parameters) {
  json means = json::object();
  for (std::size_t v = 0; v < result.variants.size(); ++v) {
    json perMetric = json::object();
    for (LabMetric metric : kMetrics) {
      json values = json::array();
      for (std::size_t f = 0; f < result.fractions.size(); ++f) {
        values.push_back(result.mean(static_cast<int>(v), static_cast<int>(f), metric));
      }
      perMetric[toString(metric)] = values;
    }
    means[result.variants[v].name] = perMetric;
  }
  json crossoverList = json::array();
  for (const LabCrossover& c : result.crossovers) {
    crossoverList.push_back(
        {{"metric", toString(c.metric)},
         {"crossFadeBeatsBlendFrom", c.s ? json(*c.s) : json(nullptr)},
         {"lastBlendWin", c.lastBlendWin ? json(*c.lastBlendWin) : json(nullptr)},
         {"tolerance", c.tolerance},
         {"crossFadeWins", c.crossFadeWins},
         {"compared", c.compared}});
  }
  json variants = json::array();
  for (const LabVariant& v : result.variants) {
    variants.push_back(
        {{"name", v.name}, {"method", toString(v.method)}, {"poseSpace", toString(v.space)}});
  }
  const TransitionParameters& p = parameters.transition;
  const ArtifactParameters& a = parameters.artifacts;
  json document{{"format", "segue-transition-lab"},
                {"version", 1},
                {"clips", result.clips},
                {"fractions", result.fractions},
                {"methods", variants},
                {"parameters",
                 {{"threshold", p.threshold},
                  {"minimumFadeLength", p.minimumFadeLength},
                  {"fixedFadeLength", p.fixedFadeLength},
                  {"fadeSourceOverRemainder", p.fadeSourceOverRemainder},
                  {"minimumBlendWeight", p.minimumBlendWeight},
                  {"maximumBlendWeight", p.maximumBlendWeight},
                  {"splineKnotSpacing", p.splineKnotSpacing},
                  {"inertializationHalfLife", p.inertializationHalfLife},
                  {"preWindow", a.preWindow},
                  {"postMargin", a.postMargin},
                  {"inertializationHalfLives", a.inertializationHalfLives},
                  {"footHeightTolerance", a.footHeightTolerance},
                  {"footSpeedTolerance", a.footSpeedTolerance},
                  {"floorPercentile", a.floorPercentile},
                  {"sampleRate", parameters.sampleRate}}},
                {"meansOverPairs", means},
                {"crossovers", crossoverList}};
  return document.dump(2) + "\n";
}

Status writeLabOutputs(const TransitionLabResult& result, const TransitionLabParameters& parameters,
                       const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    return Status(StatusCode::IoError, "cannot create the output folder: " + error.message(),
                  Location{.file = folder.string()});
  }
  const std::vector<PendingFile> files{
      {folder / "transition-lab.csv", formatLabTable(result)},
      {folder / "transition-lab-summary.csv", formatLabSummary(result)},
      {folder / "transition-lab.json", formatLabJson(result, parameters)}};
  return writeFilesAtomically(files);
}

}  // namespace segue
