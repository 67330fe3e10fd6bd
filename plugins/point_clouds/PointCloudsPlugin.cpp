// The point_clouds plugin: PCD and PLY sequences, one file per frame, through PCL io.

#include <algorithm>
#include <cctype>
#include <cmath>

#include "FlagOption.h"
#include "IntrinsicsOptions.h"
#include "PointCloudSequence.h"
#include "segue/plugin/PluginApi.h"

namespace segue::plugins {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

bool isCloudFile(const std::filesystem::path& path) {
  const std::string extension = lowerExtension(path);
  std::error_code error;
  return (extension == ".pcd" || extension == ".ply") &&
         std::filesystem::is_regular_file(path, error);
}

// Cloud files of a folder in natural order (frame9 before frame10).
std::vector<std::filesystem::path> cloudFiles(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (isCloudFile(entry.path())) files.push_back(entry.path());
  }
  const auto key = [](const std::filesystem::path& p) {
    std::string name = p.filename().string(), padded;
    // Pad digit runs so that text order equals numeric order.
    for (std::size_t i = 0; i < name.size();) {
      if (std::isdigit(static_cast<unsigned char>(name[i])) == 0) {
        padded += name[i++];
        continue;
      }
      std::size_t end = i;
      while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end])))
        ++end;
      padded += std::string(end - i < 20 ? 20 - (end - i) : 0, '0') + name.substr(i, end - i);
      i = end;
    }
    return padded;
  };
  std::sort(files.begin(), files.end(),
            [&](const auto& a, const auto& b) { return key(a) < key(b); });
  return files;
}

class PointCloudImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "point_cloud"; }
  std::string description() const override {
    return "PCD/PLY point clouds (a file, or a folder with one file per frame), organised or "
           "not, as depth frames, and their colours as a registered colour stream";
  }
  std::vector<std::string> extensions() const override { return {".pcd", ".ply", "/"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"fx, fy, cx, cy, width, height",
             "camera for unorganised clouds (default: fitted for organised clouds, else Kinect "
             "v1 640x480, 525 px)"},
            {"fps", "frame rate (default 30)"}};
  }
  bool canOpen(const std::filesystem::path& path) const override {
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) {
      return !std::filesystem::exists(path / "capture.json", error) && !cloudFiles(path).empty();
    }
    return isCloudFile(path);
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    const Location where{.file = path.string()};
    std::error_code error;
    const bool folder = std::filesystem::is_directory(path, error);
    PointCloudSequenceOptions settings;
    auto fps = options.number("fps", 30.0);
    if (!fps) return fps.status();
    settings.fps = *fps;
    if (options.contains("fx")) {
      Intrinsics k = Intrinsics::kinectV1();
      SEGUE_RETURN_IF_ERROR(applyIntrinsicsOptions(options, k));
      settings.intrinsics = k;
    }
    auto files = folder ? cloudFiles(path) : std::vector<std::filesystem::path>{path};
    auto capture = openPointCloudSequence(std::move(files), settings,
                                          (folder ? path.filename() : path.stem()).string(),
                                          options.cacheBytes);
    if (!capture) return Status(capture.status()).within(where);
    capture->setSourcePath(path);
    return capture;
  }
};

class PointCloudExporter final : public CaptureExporter {
 public:
  std::string name() const override { return "point_cloud_writer"; }
  std::string description() const override {
    return "one depth frame as a PCD or PLY cloud (metres, optical frame), coloured by the "
           "camera image when the capture's colour is registered to its depth";
  }
  std::vector<std::string> extensions() const override { return {".pcd", ".ply"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"frame", "the frame to write (default 0)"},
            {"organised",
             "1 keeps the depth grid with NaN where there is no reading, 0 writes "
             "only the points (default 1)"},
            {"binary", "1 binary (PCD compressed), 0 ASCII (default 1)"}};
  }
  Status write(const Capture& capture, const SkeletonTrack* /*track*/,
               const std::filesystem::path& path, const PluginOptions& options) const override {
    CloudWriteOptions settings;
    auto frame = options.number("frame", 0.0);
    if (!frame) return frame.status();
    if (*frame < 0.0 || *frame != std::floor(*frame) ||
        *frame >= static_cast<double>(capture.frameCount())) {
      return Status(StatusCode::InvalidArgument,
                    "option frame must be a frame of the capture, 0.." +
                        std::to_string(capture.frameCount() - 1),
                    Location{.file = path.string()});
    }
    settings.frame = static_cast<std::int64_t>(*frame);
    auto organised = flagOption(options, "organised", true);
    if (!organised) return organised.status();
    settings.organised = *organised;
    auto binary = flagOption(options, "binary", true);
    if (!binary) return binary.status();
    settings.binary = *binary;
    return writeFrameCloud(capture, path, settings);
  }
};

void registerPointClouds(PluginRegistrar* registrar) {
  registrar->addImporter(std::make_shared<PointCloudImporter>());
  registrar->addExporter(std::make_shared<PointCloudExporter>());
}

}  // namespace
}  // namespace segue::plugins

SEGUE_PLUGIN("point_clouds", "1.0", "PCD and PLY point cloud sequences and frame clouds (PCL io)",
             &segue::plugins::registerPointClouds)
