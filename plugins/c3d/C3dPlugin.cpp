// The c3d plugin: optical motion-capture trials as marker tracks (and, with Plug-in Gait
// labels, a Kinect v1 skeleton of landmarks).

#include <algorithm>
#include <cctype>
#include <fstream>

#include "C3dReader.h"
#include "segue/plugin/PluginApi.h"

namespace segue::plugins {
namespace {

class C3dImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "c3d"; }
  std::string description() const override {
    return "C3D optical motion capture (Vicon, Qualisys, Optotrak, ...): markers as a track, "
           "Plug-in Gait labels also as a Kinect v1 skeleton";
  }
  std::vector<std::string> extensions() const override { return {".c3d"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"truncated",
             "keep: read the complete frames of a file that ends early (default: "
             "refuse it)"},
            {"metres_per_unit", "metres per file unit (default: from POINT:UNITS, mm if absent)"},
            {"camera_distance",
             "metres the markers' centre is placed in front of the camera "
             "(default 3)"}};
  }
  bool canOpen(const std::filesystem::path& path) const override {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".c3d") return false;
    std::ifstream in(path, std::ios::binary);
    char first[2] = {0, 0};
    return in.read(first, 2) && first[1] == 0x50;
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    C3dOptions settings;
    if (const auto truncated = options.text("truncated")) {
      if (*truncated != "keep" && *truncated != "refuse") {
        return Status(StatusCode::InvalidArgument,
                      "option truncated must be keep or refuse, got '" + *truncated + "'");
      }
      settings.keepTruncated = *truncated == "keep";
    }
    auto units = options.number("metres_per_unit", 0.0);
    if (!units) return units.status();
    auto distance = options.number("camera_distance", 3.0);
    if (!distance) return distance.status();
    if (!(*units >= 0.0 && *units < 1e6) || !(*distance > 0.0 && *distance < 1e4)) {
      return Status(StatusCode::InvalidArgument,
                    "metres_per_unit must be positive and camera_distance 0..10000 m");
    }
    settings.metresPerUnit = *units;
    settings.cameraDistance = *distance;
    auto trial = readC3d(path, settings);
    if (!trial) return trial.status();
    return c3dToCapture(*trial, path.stem().string(), settings, path.string());
  }
};

void registerC3d(PluginRegistrar* registrar) {
  registrar->addImporter(std::make_shared<C3dImporter>());
}

}  // namespace
}  // namespace segue::plugins

SEGUE_PLUGIN("c3d", "1.0", "C3D optical motion capture", &segue::plugins::registerC3d)
