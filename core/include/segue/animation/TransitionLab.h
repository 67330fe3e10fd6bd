#pragma once
// The transition lab: the evaluation the transition paper did not do. For every ordered clip pair
// of a library and trigger times s sampled over [0, 1], every method plays the source from its
// start, triggers the target at s x source length, and the artifact metrics of
// TransitionMetrics.h are measured over one window shared by all methods at that (pair, s).
// The result tells, per metric, from which s on cross-fade beats blend: the paper's threshold
// T = 0.6 was chosen by eye; here it can be measured (docs/transition-lab.md).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "segue/animation/Animator.h"
#include "segue/animation/ClipSimilarity.h"
#include "segue/animation/TransitionMetrics.h"
#include "segue/animation/TransitionPolicy.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

struct LabVariant {
  std::string name;  // column label: "crossfade", "blend-positions", ...
  TransitionMethod method = TransitionMethod::Policy;
  PoseSpace space = PoseSpace::LocalRotations;
};
// immediate, crossfade, blend, policy, spline, inertialization (local rotations), and
// crossfade-positions, blend-positions, policy-positions.
std::vector<LabVariant> defaultLabVariants();

enum class LabMetric : std::uint8_t {
  Bounce,
  JerkEnergy,
  BoneLengthError,
  FootSliding,
  NaturalnessMean,
  NaturalnessMax
};
inline constexpr int kLabMetricCount = 6;
const char* toString(LabMetric metric);
const char* unitOf(LabMetric metric);
double metricValue(const ArtifactMetrics& metrics, LabMetric metric);

struct TransitionLabParameters {
  std::vector<double> triggerFractions;  // empty: 0, 0.05, ..., 1
  std::vector<LabVariant> variants = defaultLabVariants();
  TransitionParameters transition;
  ArtifactParameters artifacts;
  double sampleRate = 0.0;  // 0: the source clip's frame rate
  Status validate() const;
  std::vector<double> fractions() const;
};

struct LabRow {
  int source = -1;
  int target = -1;
  int fraction = -1;  // index into the fractions
  int variant = -1;
  TransitionDecision decision;
  ArtifactMetrics metrics;
};

// Where cross-fade starts to beat blend on one metric (both in local rotations).
struct LabCrossover {
  LabMetric metric = LabMetric::Bounce;
  // The smallest sampled s from which on cross-fade is never worse than blend (and better at
  // least once); none when blend wins at the last fractions or everything ties.
  std::optional<double> s;
  int crossFadeWins = 0;  // fractions where cross-fade is strictly better
  int compared = 0;
  std::optional<double> lastBlendWin;  // the largest s where blend is strictly better
  // Differences within this count as ties (metric units): float noise is not a win.
  double tolerance = 0.0;
};

struct TransitionLabResult {
  std::vector<std::string> clips;
  std::vector<double> fractions;
  std::vector<LabVariant> variants;
  std::vector<LabRow> rows;  // pair-major, then fraction, then variant
  // Mean over ordered pairs: means[(variant * fractions + fraction) * kLabMetricCount + metric].
  std::vector<double> means;
  std::vector<LabCrossover> crossovers;  // empty without a crossfade and a blend variant
  double mean(int variant, int fraction, LabMetric metric) const {
    return means[(static_cast<std::size_t>(variant) * fractions.size() +
                  static_cast<std::size_t>(fraction)) *
                     kLabMetricCount +
                 static_cast<std::size_t>(metric)];
  }
};

// Needs at least two clips. Runs the (pair, s) cases in parallel; the result does not depend
// on the number of threads.
Result<TransitionLabResult> runTransitionLab(std::shared_ptr<const ClipLibrary> library,
                                             std::shared_ptr<const ClipSimilarity> similarity,
                                             const TransitionLabParameters& parameters,
                                             const ProgressReporter& progress = {});

// Cross-fade vs blend per metric from the means of `result` (variants, fractions, means).
std::vector<LabCrossover> labCrossovers(const TransitionLabResult& result);

// One line per row.
std::string formatLabTable(const TransitionLabResult& result);
// One line per variant and fraction: the means over pairs.
std::string formatLabSummary(const TransitionLabResult& result);
// Parameters, clips, means and crossovers.
std::string formatLabJson(const TransitionLabResult& result,
                          const TransitionLabParameters& parameters);

// Writes transition-lab.csv (rows), transition-lab-summary.csv (means) and
// transition-lab.json into `folder` (created if missing), all or none.
Status writeLabOutputs(const TransitionLabResult& result, const TransitionLabParameters& parameters,
                       const std::filesystem::path& folder);

}  // namespace segue
