#pragma once
// A depth image in millimetres with the pinhole intrinsics that turn it into points.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "segue/util/Status.h"

namespace segue {

// Pinhole camera. Pixel (u, v) has its centre at integer coordinates (OpenCV's convention), so
// the point at depth z is ((u - cx) z / fx, (v - cy) z / fy, z) in the optical frame.
struct Intrinsics {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;

  static Intrinsics kinectV1() { return {}; }
  Status validate() const;
  bool operator==(const Intrinsics&) const = default;

  Eigen::Vector3f unproject(double u, double v, double depthMetres) const;
  // Pixel coordinates of a point in front of the camera (z > 0).
  Eigen::Vector2d project(const Eigen::Vector3f& point) const;
};

class DepthFrame {
 public:
  DepthFrame() = default;
  DepthFrame(Intrinsics intrinsics, std::vector<std::uint16_t> millimetres);
  // A frame of the intrinsics' size with no readings.
  explicit DepthFrame(Intrinsics intrinsics);

  const Intrinsics& intrinsics() const { return intrinsics_; }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }
  bool empty() const { return millimetres_.empty(); }

  // Row-major from the top-left pixel; 0 means no reading.
  std::span<const std::uint16_t> millimetres() const { return millimetres_; }
  std::span<std::uint16_t> millimetres() { return millimetres_; }
  std::uint16_t at(int u, int v) const {
    return millimetres_[static_cast<std::size_t>(v) * static_cast<std::size_t>(width()) +
                        static_cast<std::size_t>(u)];
  }
  std::uint16_t& at(int u, int v) {
    return millimetres_[static_cast<std::size_t>(v) * static_cast<std::size_t>(width()) +
                        static_cast<std::size_t>(u)];
  }
  std::int64_t validPixelCount() const;
  std::size_t byteSize() const { return millimetres_.size() * sizeof(std::uint16_t); }

  bool operator==(const DepthFrame&) const = default;

 private:
  Intrinsics intrinsics_;
  std::vector<std::uint16_t> millimetres_;
};

struct CloudOptions {
  double minDepthMetres = 0.0;       // readings nearer than this are dropped
  double maxDepthMetres = 1.0e9;     // and farther than this
  int stride = 1;                    // keep every stride-th pixel in u and v
};

// Points of every valid pixel, row-major order. Appends to `points` (cleared first).
void depthToCloud(const DepthFrame& frame, std::vector<Eigen::Vector3f>& points,
                  const CloudOptions& options = {});
std::vector<Eigen::Vector3f> depthToCloud(const DepthFrame& frame,
                                          const CloudOptions& options = {});

}  // namespace segue
