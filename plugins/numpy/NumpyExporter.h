#pragma once
// `segue export <capture> --out take.npz`: one skeleton track as NumPy arrays (docs/python.md).

#include "segue/plugin/PluginApi.h"

namespace segue::plugins {

class NumpyTrackExporter final : public CaptureExporter {
 public:
  std::string name() const override { return "npz"; }
  std::string description() const override {
    return "NumPy .npz of a skeleton track: positions [frames, joints, 3] in metres, states, "
           "timestamps, joint names, parents, fps (numpy.load reads it)";
  }
  std::vector<std::string> extensions() const override { return {".npz"}; }
  // Without a track, the sensor's (else the first).
  Status write(const Capture& capture, const SkeletonTrack* track,
               const std::filesystem::path& path, const PluginOptions& options) const override;
};

}  // namespace segue::plugins
