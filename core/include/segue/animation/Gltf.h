#pragma once
// glTF 2.0 binary (.glb) of a skeleton animation, what Blender, three.js and game engines
// open: a node per joint (its rest offset as translation), a skin over them with a small bone
// mesh bound to it (so that importers make an armature and show it), and one animation whose
// channels are every joint's rotation and the root's translation at the track's times. glTF is
// Y-up in metres: the optical frame's (x, y, z) is written as (x, -y, -z), as for BVH.
// Written with tinygltf (Debian's libtinygltf-dev) through AtomicFileWriter.

#include <filesystem>
#include <span>
#include <string>

#include "segue/capture/SkeletonTrack.h"
#include "segue/skeleton/Rig.h"
#include "segue/util/Status.h"

namespace segue {

struct GltfWriteOptions {
  std::string animationName = "take";
  bool boneMesh = true;  // the skinned bone mesh (without it: nodes and animation only)
};

// `frames` are poses of `rig` at `fps`.
Status writeGltf(const std::filesystem::path& file, const Rig& rig,
                 std::span<const LocalPose> frames, double fps,
                 const GltfWriteOptions& options = {});

// A positional track: a rig estimated from it (as writeTrackBvh does), resampled to `fps`.
Status writeTrackGltf(const std::filesystem::path& file, const SkeletonTrack& track, double fps,
                      const Rig* rig = nullptr, const GltfWriteOptions& options = {});

}  // namespace segue
