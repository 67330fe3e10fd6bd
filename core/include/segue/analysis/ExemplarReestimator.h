#pragma once
// Exemplar re-estimation (the motion-graph paper §3.1): frames whose sensor skeleton fits their
// person points are exemplars; every failing frame takes the exemplar skeleton that fits its points
// best, and is rejected when even that one does not pass.
//
// Two searches return the same answer for every frame: a brute-force reference that scores
// every exemplar, and a pruned search that skips exemplars whose lower bound (from a coarse
// cell summary of the points) already exceeds the best score found, and abandons exact scores
// once their running sum passes the best. Ties go to the lowest pool index in both.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "segue/analysis/FitAccuracy.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

enum class ExemplarPool : std::uint8_t {
  Capture,  // a frame takes exemplars from its own capture only
  Session,  // from every capture given to the same run
};
const char* toString(ExemplarPool pool);

enum class ExemplarSearch : std::uint8_t { BruteForce, Pruned };
const char* toString(ExemplarSearch search);

struct ExemplarReestimatorOptions {
  FitMeasure measure = FitMeasure::NearestJoint;
  double thresholdMetres = parameter_defaults::kFitThreshold;
  ExemplarPool pool = ExemplarPool::Capture;
  // Translate the exemplar so that its frame's point centroid lands on the failing frame's
  // point centroid before scoring (and in the output). Off in the paper.
  bool alignTranslation = false;
  ExemplarSearch search = ExemplarSearch::Pruned;
  // Cell edges of the two point summaries the pruned search bounds with (metres).
  double coarseCellMetres = 0.25;
  double fineCellMetres = 0.06;
  Status validate() const;
};

// One capture's input. `clouds` holds one point set per sensor frame (the segmented person).
struct ReestimationInput {
  std::string captureName;
  const SkeletonTrack* sensor = nullptr;
  std::span<const PointSetView> clouds;
  const SkeletonTrack* truth = nullptr;  // optional: per-joint error against ground truth
};

enum class FrameStatus : std::uint8_t {
  Valid,        // passes with its own sensor skeleton
  Exemplar,     // passes with its own skeleton, and some failing frame took it
  Reestimated,  // failed, an exemplar's skeleton passes
  Rejected,     // failed, and no exemplar passes (or none could be tried)
  // Failed (or re-estimated), and an articulated fit started from its exemplar or sensor skeleton
  // passes (segue/fitting/ReestimationRefinement.h); not produced by the paper's method.
  Refined,
};
const char* toString(FrameStatus status);

enum class RejectReason : std::uint8_t {
  None,
  NoPoints,  // the frame has no person points: nothing to fit
  // The frame's person points were dropped as a segmentation glitch: not a skeleton failure.
  ImplausibleSegmentation,
  NoExemplars,     // the pool is empty
  AboveThreshold,  // the best exemplar still fits worse than the threshold
};
const char* toString(RejectReason reason);

struct FrameReestimation {
  FrameStatus status = FrameStatus::Rejected;
  RejectReason reason = RejectReason::None;
  FitProblem sensorProblem = FitProblem::None;  // why fitBefore is undefined, when it is
  double fitBefore = 0.0;           // NaN when undefined (no points, no usable sensor joint)
  double fitAfter = 0.0;            // the fit of the kept skeleton; NaN when undefined
  int exemplarCapture = -1;         // index into the run's inputs; -1 when none
  std::int64_t exemplarFrame = -1;  // frame of that capture
};

struct JointErrors {
  std::vector<double> meanMetres;  // per joint; NaN where no sample
  std::vector<std::int64_t> samples;
  double overallMetres = 0.0;  // mean over every sample; NaN when none
};

// Against the ground-truth track, on the same frames for both tracks: the frames accepted
// after re-estimation, and the re-estimated frames alone (where the two tracks differ).
struct TruthComparison {
  std::vector<std::string> jointNames;
  JointErrors sensorAccepted, reestimatedAccepted;
  JointErrors sensorChanged, reestimatedChanged;
};

struct CaptureReestimationSummary {
  std::int64_t frames = 0;
  std::int64_t valid = 0, exemplar = 0, reestimated = 0, rejected = 0, refined = 0;
  std::int64_t noPoints = 0;                 // frames without person points
  std::int64_t implausibleSegmentation = 0;  // of those, dropped as a segmentation glitch
  std::int64_t noSensorSkeleton = 0;         // frames whose sensor skeleton has no usable joint
  std::int64_t exemplarCandidates = 0;
  double fractionValidBefore() const;  // (valid + exemplar) / frames
  double fractionValidAfter() const;   // (valid + exemplar + reestimated + refined) / frames
  double fractionRejected() const;
};

struct CaptureReestimation {
  std::string captureName;
  std::vector<FrameReestimation> frames;
  SkeletonTrack track;  // role Reestimated; rejected frames keep the sensor positions, NotTracked
  CaptureReestimationSummary summary;
  std::optional<TruthComparison> truth;
};

// What the search did, for benchmarks and reports.
struct ReestimationSearchStatistics {
  std::int64_t queries = 0;    // failing frames searched
  std::int64_t poolPairs = 0;  // queries x pool size: what brute force scores exactly
  std::int64_t coarseBounds = 0;
  std::int64_t fineBounds = 0;
  std::int64_t exactScores = 0;      // exact evaluations started
  std::int64_t abandonedScores = 0;  // of which stopped early
  double searchSeconds = 0.0;
};

struct ReestimationResult {
  std::vector<CaptureReestimation> captures;
  ReestimationSearchStatistics search;
  ExemplarReestimatorOptions options;
};

// The counts of a capture's statuses and problems (again after a refinement changed statuses).
CaptureReestimationSummary summariseReestimation(std::span<const FrameReestimation> frames,
                                                 std::int64_t exemplarCandidates);

// The sensor and the re-estimated track against ground truth, on the same samples: frames
// accepted after re-estimation, and the frames whose skeleton changed (re-estimated, refined).
TruthComparison compareWithTruth(const SkeletonTrack& sensor, const SkeletonTrack& reestimated,
                                 const SkeletonTrack& truth,
                                 std::span<const FrameReestimation> frames);

class ExemplarReestimator {
 public:
  explicit ExemplarReestimator(ExemplarReestimatorOptions options) : options_(options) {}
  const ExemplarReestimatorOptions& options() const { return options_; }

  // Checks the options and the inputs: a sensor track per input, one point set per frame,
  // one joint set across the pool.
  Status validate(std::span<const ReestimationInput> inputs) const;
  Result<ReestimationResult> run(std::span<const ReestimationInput> inputs,
                                 const ProgressReporter& progress = {}) const;

 private:
  ExemplarReestimatorOptions options_;
};

}  // namespace segue
