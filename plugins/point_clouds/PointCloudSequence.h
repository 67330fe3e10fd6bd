#pragma once
// Point cloud sequences (one PCD or PLY file per frame, organised or not) read through PCL io
// and presented as depth frames, core's depth stream: an organised cloud keeps its pixel grid
// (intrinsics fitted to its points); an unorganised one is projected through a pinhole camera
// keeping the nearest point per pixel. Clouds with colour (an rgb or rgba field) also give a
// colour stream, registered to the depth by construction: each pixel takes the colour of the
// point that gave its depth (every grid cell's own colour for an organised cloud).

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <vector>

#include "segue/capture/Capture.h"

namespace segue::plugins {

struct PointCloudFrame {
  std::vector<Eigen::Vector3f> points;  // metres, optical frame; NaN where a pixel has none
  std::vector<std::uint8_t> rgb;        // 3 bytes per point, or empty: the cloud has no colour
  int width = 0;                        // organised: grid width; unorganised: point count
  int height = 0;                       // organised: grid height; unorganised: 1
  bool organised() const { return height > 1; }
  bool hasColour() const { return !rgb.empty(); }
  std::int64_t finiteCount() const;
};

// One .pcd or .ply file. PCL's own reader; its failures become a Status.
Result<PointCloudFrame> readPointCloudFile(const std::filesystem::path& file);

// Pinhole intrinsics that best explain an organised cloud's grid (least squares of
// u = fx x / z + cx and v = fy y / z + cy over its finite points).
Result<Intrinsics> fitIntrinsics(const PointCloudFrame& cloud);

// The depth image of a cloud seen through `intrinsics`: organised clouds pixel for pixel,
// unorganised ones projected (nearest point wins). Depths beyond 65.535 m are no reading.
DepthFrame cloudToDepth(const PointCloudFrame& cloud, const Intrinsics& intrinsics);

// The colour image that goes with cloudToDepth's depth: each pixel the colour of the point that
// gave its depth (organised clouds: of every cell, with or without depth), black elsewhere.
// The cloud must have colour.
ColourFrame cloudToColour(const PointCloudFrame& cloud, const Intrinsics& intrinsics);

struct CloudWriteOptions {
  std::int64_t frame = 0;
  bool organised = true;  // the depth grid, NaN where a pixel has no reading; else valid points
  bool binary = true;     // PCD binary_compressed / PLY binary; else ASCII
};

// Frame `options.frame` of a capture's depth as a .pcd or .ply cloud (metres, the optical
// frame, as they are read), with each point's colour when the capture's colour stream is
// registered to its depth. Written to a temporary file and renamed, so a failure leaves what
// was there. Reading the file back gives the same depth frame (and colour image) again.
Status writeFrameCloud(const Capture& capture, const std::filesystem::path& file,
                       const CloudWriteOptions& options);

struct PointCloudSequenceOptions {
  std::optional<Intrinsics> intrinsics;  // default: fitted (organised) or Kinect v1
  double fps = 30.0;
};

// `files` are the frames in order; the first is read at once (to fix the intrinsics and fail
// early), the rest lazily.
Result<Capture> openPointCloudSequence(std::vector<std::filesystem::path> files,
                                       const PointCloudSequenceOptions& options, std::string name,
                                       std::size_t cacheBytes);

}  // namespace segue::plugins
