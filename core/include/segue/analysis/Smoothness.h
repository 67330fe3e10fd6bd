#pragma once
// Temporal smoothness of a skeleton track (the motion-graph paper §4.1): the mean over a clip of
// DistMotion(t, t + 1), the distance between consecutive multi-frame poses. A correctly
// estimated motion is smooth, so lower is better.

#include <cstdint>

#include "segue/analysis/PoseFeatures.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Status.h"

namespace segue {

struct SmoothnessOptions {
  FeatureSpec features;  // DistPose's feature points (default head, hands, feet, hip-relative)
  int window = parameter_defaults::kSimilarityWindow;  // N of eq. 3
  Status validate() const;
};

struct SmoothnessResult {
  double meanDistMotion = 0.0;  // metres (a sum over feature points, averaged over the window)
  std::int64_t terms = 0;       // pairs (t, t + 1) that entered the mean
  // Pairs left out because a frame of either window lacks a feature joint (not tracked or
  // not finite), e.g. the rejected frames of a re-estimated track.
  std::int64_t skippedTerms = 0;
};

// Every pair (t, t + 1) whose windows lie inside the clip (t from N - 1 to frames - N - 2)
// and whose frames all hold the feature joints counts. A clip shorter than 2N + 1 frames, or
// one where no pair qualifies, is an error that says which.
Result<SmoothnessResult> smoothness(const SkeletonTrack& track, const SmoothnessOptions& options);

}  // namespace segue
