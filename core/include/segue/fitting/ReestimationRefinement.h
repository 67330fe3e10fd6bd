#pragma once
// Re-estimation past the exemplar pool (docs/fitting.md, "Refinement"): the paper re-estimates a
// failing frame only by copying the exemplar skeleton that fits it best, and rejects the frame
// when none fits within the threshold. Refinement starts an articulated fit from that exemplar
// (and from the frame's own sensor skeleton) and keeps the fitted skeleton where it is accepted.
// The paper's method runs first, unchanged: its result is the reference this improves on.
//
// Acceptance. The paper's test (mean distance of the points to the nearest joint at most 0.1 m)
// cannot accept a correct skeleton: joints lie inside the body, so the true skeleton of the
// synthetic person scores 0.11-0.13 m on every frame of both sample sessions, and the sensor
// frames that pass are those whose joints the sensor pulled towards the visible surface. The
// default therefore accepts a fit that explains the points (the body surface within the
// lost-tracking limits of SkeletonFittingOptions); the paper's test remains available.

#include <optional>
#include <span>

#include "segue/analysis/ExemplarReestimator.h"
#include "segue/capture/DepthFrame.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

enum class RefinementAcceptance : std::uint8_t {
  BodyFit,       // the fitted body explains the points (default)
  PaperMeasure,  // the fitted skeleton passes the re-estimation's threshold by its measure
};
const char* toString(RefinementAcceptance acceptance);

struct RefinementOptions {
  SkeletonFittingOptions fitting;
  RefinementAcceptance acceptance = RefinementAcceptance::BodyFit;
};

struct RefinementStatistics {
  std::int64_t attempted = 0;  // re-estimated and rejected frames with points
  std::int64_t refined = 0;    // of those, now Refined
  std::int64_t rescued = 0;    // of those, rejected by the exemplar method
  double seconds = 0.0;
};

// Refines `result` (from ExemplarReestimator::run over the same `inputs`) in place: accepted
// frames become FrameStatus::Refined with the fitted skeleton in the re-estimated track (their
// fitAfter is the paper's measure of it, whatever the acceptance); summaries and truth
// comparisons are recomputed. `intrinsics` holds one entry per input (nullopt: no
// depth camera, no free-space term). Frames are fitted in parallel and independently, so the
// result does not depend on the thread count.
Result<RefinementStatistics> refineReestimation(
    std::span<const ReestimationInput> inputs,
    std::span<const std::optional<Intrinsics>> intrinsics, const RefinementOptions& options,
    ReestimationResult& result, const ProgressReporter& progress = {});

}  // namespace segue
