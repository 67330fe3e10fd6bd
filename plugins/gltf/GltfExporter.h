#pragma once
// `segue export <capture> --out take.glb`: a skeleton track as a glTF 2.0 skinned skeleton with
// its animation (Blender, three.js, game engines).

#include "segue/plugin/PluginApi.h"

namespace segue::plugins {

class GltfTrackExporter final : public CaptureExporter {
 public:
  std::string name() const override { return "gltf"; }
  std::string description() const override {
    return "glTF 2.0 binary (.glb) of a skeleton track: a skinned skeleton with a bone mesh and "
           "its animation, Y-up, metres";
  }
  std::vector<std::string> extensions() const override { return {".glb"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"fps", "frame rate of the animation (default: the capture's)"},
            {"bones", "1: a skinned bone mesh so that importers show the skeleton (default 1)"}};
  }
  // Without a track, the re-estimated, then derived, then sensor one (as the BVH writer).
  Status write(const Capture& capture, const SkeletonTrack* track,
               const std::filesystem::path& path, const PluginOptions& options) const override;
};

}  // namespace segue::plugins
