// The depth_images plugin: folders of raw uint16 frames and of 16-bit PNGs (TUM RGB-D style).

#include <cmath>
#include <cstring>
#include <fstream>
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

// Width and height of a 16-bit greyscale PNG (a depth image) from its IHDR chunk; nothing for
// any other file.
std::optional<std::pair<int, int>> grey16PngSize(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char header[26] = {};
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return std::nullopt;
  if (std::memcmp(header, "\x89PNG\r\n\x1a\n", 8) != 0 || std::memcmp(header + 12, "IHDR", 4) != 0)
    return std::nullopt;
  const auto word = [&](int at) {
    return static_cast<int>(header[at] << 24U | header[at + 1] << 16U | header[at + 2] << 8U |
                            header[at + 3]);
  };
  if (header[24] != 16 || header[25] != 0) return std::nullopt;  // 16 bits, greyscale
  return std::pair{word(16), word(20)};
}

// A folder of 16-bit greyscale PNGs that says nothing of its camera (no depth.txt, no
// intrinsics.txt): what most depth data sets ship (URFD, ...).
bool isBareDepthPngFolder(const std::filesystem::path& folder) {
  if (isFile(folder / "depth.txt") || isFile(folder / kIntrinsicsFile)) return false;
  const auto files = frameFiles(folder, ".png");
  return !files.empty() && grey16PngSize(files.front()).has_value();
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
           "colour images when it has rgb.txt), a folder of PNGs with intrinsics.txt, or a bare "
           "folder of 16-bit PNGs (a Kinect v1 camera assumed, said in a note)";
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
    if (isFile(path / kIntrinsicsFile)) return !frameFiles(path, ".png").empty();
    return isBareDepthPngFolder(path);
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
    // Nothing says what camera took the frames: a Kinect v1 (the sensor most such data sets
    // used), its focal length scaled to the images' size, millimetres, 30 fps, said in a note.
    std::string assumed;
    if (!tumDepth && !isFile(path / kIntrinsicsFile) && !files.empty()) {
      if (const auto size = grey16PngSize(files.front())) {
        const double scale = static_cast<double>(size->first) / defaults.intrinsics.width;
        defaults.intrinsics = Intrinsics{.width = size->first,
                                         .height = size->second,
                                         .fx = 525.0 * scale,
                                         .fy = 525.0 * scale,
                                         .cx = (size->first - 1) / 2.0,
                                         .cy = (size->second - 1) / 2.0};
        std::vector<std::string> guessed;
        for (const char* key : {"fx", "fy", "cx", "cy", "depth_scale", "fps"}) {
          if (!options.contains(key)) guessed.emplace_back(key);
        }
        if (!guessed.empty()) {
          std::string keys;
          for (const std::string& key : guessed)
            keys += (keys.empty() ? "" : ", ") + key;
          assumed = "no intrinsics.txt: assumed a Kinect v1 depth camera for " + keys +
                    " (fx = fy = 525 px at 640 pixels wide, here " + std::to_string(size->first) +
                    "x" + std::to_string(size->second) +
                    "; millimetres; 30 fps); an intrinsics.txt beside the frames or --option " +
                    guessed.front() + "=... sets them";
        }
      }
    }
    auto settings = settingsFor(path, defaults, options);
    if (!settings) return Status(settings.status()).within(where);
    auto capture = openPngDepthFrames(std::move(files), *settings, path.filename().string(),
                                      options.cacheBytes);
    if (!capture) return Status(capture.status()).within(where);
    capture->setSourcePath(path);
    if (!assumed.empty()) capture->addNote(assumed);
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
