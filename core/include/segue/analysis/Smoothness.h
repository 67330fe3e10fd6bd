#pragma once
// Temporal smoothness of a skeleton track (the motion-graph paper §4.1): the mean over a clip of
// DistMotion(t, t + 1), the distance between consecutive multi-frame poses. A correctly
// estimated motion is smooth, so lower is better.

#include <cstdint>
#include <span>
#include <vector>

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

// Smoothness of several tracks of one capture (raw, re-estimated, filtered, truth) on the same
// frame pairs: those every track defines. Averaging each over its own pairs would compare
// different frames (a re-estimated track drops every window touching a rejected frame). Result
// k is track k's: terms is the common pair count, skippedTerms the pairs left out. A null track
// is NotFound; a track unusable on its own keeps its own error, and one that shares no pair
// with the usable tracks before it is an error of its own; both are left out of the
// intersection. Tracks of different lengths are an error for all.
std::vector<Result<SmoothnessResult>> smoothnessOnCommonPairs(
    std::span<const SkeletonTrack* const> tracks, const SmoothnessOptions& options);

}  // namespace segue
