#pragma once
// The re-estimated track and its comparison with ground truth (internal to analysis).

#include <span>
#include <vector>

#include "segue/analysis/ExemplarReestimator.h"

namespace segue::detail {

// Valid and exemplar frames keep the sensor skeleton, re-estimated frames take their
// exemplar's (shifted by the centroid difference when aligning), rejected frames keep the
// sensor positions with every joint NotTracked.
SkeletonTrack buildReestimatedTrack(int capture, std::span<const ReestimationInput> inputs,
                                    std::span<const FrameReestimation> frames, bool align,
                                    const std::vector<std::vector<Eigen::Vector3f>>& centres);

}  // namespace segue::detail
