#pragma once
// How smooth a stitched walk is: the pose jump across each seam (DistPose of the two frames
// either side, raw and smoothed), the bone-length change the position-space spline causes, and
// the paper's smoothness (001 §4.1: mean DistMotion(t, t + 1)) of the whole track.

#include <cstdint>
#include <vector>

#include "segue/analysis/GraphWalk.h"
#include "segue/analysis/PoseFeatures.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Status.h"

namespace segue {

struct SeamMetrics {
  std::int64_t frame = 0;  // last stitched frame before the seam
  EdgeKind kind = EdgeKind::Transition;
  float edgeCost = 0.0F;  // DistMotion of the edge taken
  int replacedEachSide = 0;
  int jointsSmoothed = 0;
  double jumpRaw = 0.0;       // DistPose(frame, frame + 1) of the plain concatenation, metres
  double jumpSmoothed = 0.0;  // the same after smoothing
  // Largest |bone length smoothed - bone length raw| over the replaced frames, metres: the
  // spline works on positions, which do not keep bone lengths.
  double maxBoneLengthChange = 0.0;
};

struct WalkMetrics {
  int window = parameter_defaults::kSimilarityWindow;
  std::vector<SeamMetrics> seams;
  // Mean DistPose(t, t + 1) of the raw track away from seams: what a jump compares against.
  double typicalStep = 0.0;
  double smoothnessRaw = 0.0;       // mean DistMotion(t, t + 1), plain concatenation
  double smoothnessSmoothed = 0.0;  // the same after smoothing
};

// Features are taken with `spec` (usually the one the graph was built with). Frames whose
// features are untracked do not count towards the means; a seam next to one reports NaN.
// Fails when the stitched track is too short for one DistMotion(t, t + 1) (2 x window + 1
// frames).
Result<WalkMetrics> measureStitchedWalk(const StitchedWalk& walk, const GraphWalk& graphWalk,
                                        const FeatureSpec& spec, int window);

}  // namespace segue
