#pragma once
// A skeleton track smoothed over time by a centred Gaussian: the offline counterpart of the Holt
// filter (no lag), for work that needs the pose without the sensor's frame-to-frame jitter, such
// as posing a person's cloud from one skeleton onto another (docs/cloud-animation.md).

#include "segue/capture/SkeletonTrack.h"
#include "segue/util/Status.h"

namespace segue {

// Each joint's position at frame f becomes the Gaussian-weighted mean (sigma `sigmaFrames`, over
// +-3 sigma) of its positions in the frames around f where it has one; a joint without one at f
// keeps its state and position. Tracking states and confidences are unchanged. sigma 0 returns
// the track as it is.
Result<SkeletonTrack> smoothTrackOverTime(const SkeletonTrack& track, double sigmaFrames);

}  // namespace segue
