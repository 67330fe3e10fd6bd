#pragma once
// UTKinect-Action3D skeletons: joints_sXX_eYY.txt (one row per stored frame: frame index then
// 20 joints x y z in Kinect v1 skeleton space) and actionLabel.txt (action ranges in frame
// indices). Rows are sparse (about every 4th frame of a 30 Hz stream) and some indices repeat.

#include <filesystem>
#include <optional>

#include "segue/capture/Capture.h"

namespace segue::plugins {

inline constexpr double kUtKinectSensorFps = 30.0;

struct UtKinectOptions {
  // The label file; by default actionLabel.txt beside the joints file (optional there).
  std::optional<std::filesystem::path> labels;
};

// One track frame per distinct stored frame index (a repeated index keeps its first row), with
// the true timestamp index / 30 s. The capture's fps is the mean stored rate, so its duration is
// right; action labels become segments over the stored frames inside each range.
Result<Capture> readUtKinect(const std::filesystem::path& jointsFile,
                             const UtKinectOptions& options = {});

// "s01_e01" from ".../joints_s01_e01.txt"; empty when the name does not follow the pattern.
std::string utKinectSequenceName(const std::filesystem::path& jointsFile);

}  // namespace segue::plugins
