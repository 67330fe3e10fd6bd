#pragma once
// NTU RGB+D `.skeleton` files (Kinect v2, 25 joints, up to six bodies per frame),
// whitespace-separated: frame count; per frame a body count; per body the tracking id, six
// integers (clipped edges, hand left confidence/state, hand right confidence/state,
// restricted), lean x y, tracking state, joint count, then per joint x y z, depthX depthY,
// colorX colorY, orientation w x y z, tracking state.

#include <filesystem>

#include "segue/capture/Capture.h"

namespace segue::plugins {

inline constexpr double kNtuFps = 30.0;
inline constexpr int kNtuMaxBodies = 6;  // what the Kinect v2 tracks at once

// One sensor track per tracking id, in order of first appearance ("body 0", "body 1", ...);
// frames where a body is absent are NotTracked. Joints are reordered from the SDK's JointType
// order to JointSet::kinectV2() (by name) and converted to the optical frame.
Result<Capture> readNtuSkeleton(const std::filesystem::path& file);

}  // namespace segue::plugins
