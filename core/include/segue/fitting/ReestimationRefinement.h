#pragma once
// Re-estimation past the exemplar pool (docs/fitting.md, "Refinement"): the paper re-estimates a
// failing frame only by copying the exemplar skeleton that fits it best, and rejects the frame
// when none fits within the threshold. Refinement starts an articulated fit from that exemplar
// (and from the frame's own sensor skeleton) and keeps the fitted skeleton where it passes the
// same threshold by the same measure. The paper's method runs first, unchanged: its result is
// the reference this improves on.

#include <optional>
#include <span>

#include "segue/analysis/ExemplarReestimator.h"
#include "segue/capture/DepthFrame.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

struct RefinementStatistics {
  std::int64_t attempted = 0;      // re-estimated and rejected frames with points
  std::int64_t refined = 0;        // of those, now Refined
  std::int64_t rescued = 0;        // of those, rejected by the exemplar method
  double seconds = 0.0;
};

// Refines `result` (from ExemplarReestimator::run over the same `inputs`) in place: frames that
// pass become FrameStatus::Refined with the fitted skeleton in the re-estimated track; summaries
// and truth comparisons are recomputed. `intrinsics` holds one entry per input (nullopt: no
// depth camera, no free-space term). Frames are fitted in parallel and independently, so the
// result does not depend on the thread count.
Result<RefinementStatistics> refineReestimation(std::span<const ReestimationInput> inputs,
                                                std::span<const std::optional<Intrinsics>> intrinsics,
                                                const SkeletonFittingOptions& options,
                                                ReestimationResult& result,
                                                const ProgressReporter& progress = {});

}  // namespace segue
