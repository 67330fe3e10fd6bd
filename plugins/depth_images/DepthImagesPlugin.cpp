// The depth_images plugin: folders of raw uint16 frames and of 16-bit PNGs (TUM RGB-D style).

#include <cmath>
#include <optional>

#include "DepthImageFolder.h"
#include "FlagOption.h"
#include "IntrinsicsOptions.h"
#include "segue/plugin/PluginApi.h"

namespace segue::plugins {
namespace {

const char* const kIntrinsicsFile = "intrinsics.txt";

bool isDirectory(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_directory(path, error);
}
bool isFile(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

std::vector<PluginOptionInfo> settingOptions(const std::string& scaleDefault) {
  return {{"width", "frame width in pixels (default 640)"},
          {"height", "frame height in pixels (default 480)"},
          {"fx", "focal length in pixels (default 525)"},
          {"fy", "focal length in pixels (default 525)"},
          {"cx", "principal point (default 319.5)"},
          {"cy", "principal point (default 239.5)"},
          {"depth_scale", "stored units per metre (default " + scaleDefault + ")"},
          {"fps", "frame rate (default 30)"}};
}

// Defaults, then the folder's intrinsics.txt, then the user's options.
Result<DepthFolderSettings> settingsFor(const std::filesystem::path& folder,
                                        DepthFolderSettings settings,
                                        const PluginOptions& options) {
  if (isFile(folder / kIntrinsicsFile)) {
    auto read = readIntrinsicsFile(folder / kIntrinsicsFile, settings);
    if (!read) return read.status();
    settings = *read;
  }
  for (auto [key, target] :
       {std::pair{"depth_scale", &settings.unitsPerMetre}, {"fps", &settings.fps}}) {
    auto value = options.number(key, *target);
    if (!value) return value.status();
    *target = *value;
  }
  SEGUE_RETURN_IF_ERROR(applyIntrinsicsOptions(options, settings.intrinsics));
  return settings;
}

class RawDepthImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "raw_depth"; }
  std::string description() const override {
    return "raw uint16 little-endian depth frames (a .raw file or a folder of them), "
           "millimetres, size and intrinsics from options or intrinsics.txt";
  }
  std::vector<std::string> extensions() const override { return {".raw", "/"}; }
  std::vector<PluginOptionInfo> options() const override { return settingOptions("1000"); }
  bool canOpen(const std::filesystem::path& path) const override {
    if (isFile(path)) return path.extension() == ".raw";
    return isDirectory(path) && !frameFiles(path, ".raw").empty();
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    const bool folder = isDirectory(path);
    const std::filesystem::path directory = folder ? path : path.parent_path();
    auto settings = settingsFor(directory, {}, options);
    if (!settings) return Status(settings.status()).within(Location{.file = path.string()});
    auto files = folder ? frameFiles(path, ".raw") : std::vector<std::filesystem::path>{path};
    const std::string name = (folder ? path.filename() : path.stem()).string();
    auto capture = openRawDepthFrames(std::move(files), *settings, name, options.cacheBytes);
    if (capture) capture->setSourcePath(path);
    if (!capture) return Status(capture.status()).within(Location{.file = path.string()});
    return capture;
  }
};

class PngDepthImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "png_depth"; }
  std::string description() const override {
    return "16-bit PNG depth folders: a TUM RGB-D sequence (depth.txt, scale 5000, and its "
           "colour images when it has rgb.txt) or a folder of PNGs with intrinsics.txt";
  }
  std::vector<std::string> extensions() const override { return {"/"}; }
  std::vector<PluginOptionInfo> options() const override {
    std::vector<PluginOptionInfo> options = settingOptions("5000 for TUM sequences, else 1000");
    options.push_back({"colour",
                       "TUM sequences: 1 also reads the colour images of rgb.txt, 0 "
                       "opens the depth alone (default 1)"});
    return options;
  }
  bool canOpen(const std::filesystem::path& path) const override {
    if (!isDirectory(path) || isFile(path / "capture.json")) return false;  // native captures
    if (isFile(path / "depth.txt")) return true;
    return isFile(path / kIntrinsicsFile) && !frameFiles(path, ".png").empty();
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    const Location where{.file = path.string()};
    DepthFolderSettings defaults;
    std::vector<std::filesystem::path> files;
    std::optional<TimedFrames> tumDepth;
    if (isFile(path / "depth.txt")) {
      auto listed = readTumFrameList(path / "depth.txt");
      if (!listed) return listed.status();
      defaults.unitsPerMetre = 5000.0;
      if (listed->fps() > 0.0) defaults.fps = listed->fps();
      files = listed->files;
      tumDepth = std::move(listed).value();
    } else {
      files = frameFiles(path, ".png");
    }
    auto settings = settingsFor(path, defaults, options);
    if (!settings) return Status(settings.status()).within(where);
    auto capture = openPngDepthFrames(std::move(files), *settings, path.filename().string(),
                                      options.cacheBytes);
    if (!capture) return Status(capture.status()).within(where);
    capture->setSourcePath(path);
    // A PNG that does not decode is found now rather than in the middle of the work.
    auto first = capture->depthFrame(0);
    if (!first) return first.status();
    auto withColour = flagOption(options, "colour", true);
    if (!withColour) return Status(withColour.status()).within(where);
    if (tumDepth && *withColour && isFile(path / "rgb.txt")) {
      auto colour = readTumFrameList(path / "rgb.txt");
      if (!colour) return colour.status();
      SEGUE_RETURN_IF_ERROR(attachTumColour(*capture, *tumDepth, *colour).within(where));
    }
    return capture;
  }
};

void registerDepthImages(PluginRegistrar* registrar) {
  registrar->addImporter(std::make_shared<RawDepthImporter>());
  registrar->addImporter(std::make_shared<PngDepthImporter>());
}

}  // namespace
}  // namespace segue::plugins

SEGUE_PLUGIN("depth_images", "1.0", "Depth image folders: raw uint16 frames, 16-bit PNG (TUM)",
             &segue::plugins::registerDepthImages)
