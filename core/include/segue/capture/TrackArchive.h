#pragma once
// One skeleton track as NumPy arrays in an .npz archive (docs/python.md): what a researcher
// loads with numpy.load alone.
//
//   positions    float32 [frames, joints, 3]  metres, camera optical frame (+x right, +y down,
//                                              +z forward); NaN where a joint is not tracked
//   states       uint8   [frames, joints]     0 not tracked, 1 inferred, 2 tracked
//   confidences  float32 [frames, joints]     0..1
//   timestamps   float64 [frames]             seconds
//   joint_names  str     [joints]
//   parents      int32   [joints]             parent joint index, -1 for the root
//   landmarks    str     [joints]             the anatomical landmark of each joint ("Other")
//   fps          float64 scalar
//   capture, track, role, joint_set  str scalars

#include <filesystem>

#include "segue/capture/Capture.h"
#include "segue/util/Status.h"

namespace segue {

Status writeTrackArchive(const Capture& capture, const SkeletonTrack& track,
                         const std::filesystem::path& file);

}  // namespace segue
