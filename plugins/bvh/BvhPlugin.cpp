// The bvh plugin: BVH import (any hierarchy and rotation order, positions by forward
// kinematics, metres in the optical frame).

#include <algorithm>
#include <cctype>

#include "BvhReader.h"
#include "ExportedTrack.h"
#include "segue/animation/Bvh.h"
#include "segue/plugin/PluginApi.h"

namespace segue::plugins {
namespace {

class BvhImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "bvh"; }
  std::string description() const override {
    return "BVH motion capture (any hierarchy and rotation order) as joint positions";
  }
  std::vector<std::string> extensions() const override { return {".bvh"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"scale",
             "metres per file unit (default: the unit among m, cm, mm, inch and CMU's "
             "0.0564 m that makes the figure closest to 1.7 m tall)"},
            {"camera_distance", "metres the figure is placed in front of the camera (default 3)"}};
  }
  bool canOpen(const std::filesystem::path& path) const override {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::error_code error;
    return extension == ".bvh" && std::filesystem::is_regular_file(path, error);
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    BvhCaptureOptions settings;
    if (options.contains("scale")) {
      auto scale = options.number("scale", 0.0);
      if (!scale) return scale.status();
      settings.metresPerUnit = *scale;
    }
    auto distance = options.number("camera_distance", settings.cameraDistance);
    if (!distance) return distance.status();
    settings.cameraDistance = *distance;
    auto bvh = readBvh(path);
    if (!bvh) return bvh.status();
    auto capture = bvhToCapture(*bvh, settings, path.stem().string());
    if (!capture) return Status(capture.status()).within(Location{.file = path.string()});
    capture->setSourcePath(path);
    return capture;
  }
};

// Export wraps the animation area's writer (segue/animation/Bvh.h): the track is solved onto
// a fixed-bone rig (estimated from the track) and written Y-up with the joint set's hierarchy.
class BvhExporter final : public CaptureExporter {
 public:
  std::string name() const override { return "bvh_writer"; }
  std::string description() const override {
    return "BVH of a skeleton track (re-estimated, stitched or sensor), Y-up, the joint set's "
           "hierarchy";
  }
  std::vector<std::string> extensions() const override { return {".bvh"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"fps", "frame rate of the file (default: the capture's)"},
            {"units_per_metre", "BVH length units per metre (default 100: centimetres)"}};
  }
  Status write(const Capture& capture, const SkeletonTrack* track,
               const std::filesystem::path& path, const PluginOptions& options) const override {
    auto exported = exportedTrack(
        capture, track, {TrackRole::Reestimated, TrackRole::Derived, TrackRole::Sensor}, path);
    if (!exported) return exported.status();
    auto fps = options.number("fps", capture.fps());
    if (!fps) return fps.status();
    auto units = options.number("units_per_metre", 100.0);
    if (!units) return units.status();
    segue::BvhWriteOptions write;
    write.unitsPerMetre = *units;
    return writeTrackBvh(path, **exported, *fps, nullptr, write);
  }
};

void registerBvh(PluginRegistrar* registrar) {
  registrar->addImporter(std::make_shared<BvhImporter>());
  registrar->addExporter(std::make_shared<BvhExporter>());
}

}  // namespace
}  // namespace segue::plugins

SEGUE_PLUGIN("bvh", "1.0", "BVH motion capture import and export", &segue::plugins::registerBvh)
