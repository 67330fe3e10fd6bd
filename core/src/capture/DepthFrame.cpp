#include "segue/capture/DepthFrame.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace segue {

Status Intrinsics::validate() const {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    return Status(StatusCode::InvalidArgument, "image size " + std::to_string(width) + "x" +
                                                   std::to_string(height) + " is outside 1..16384");
  }
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0.0 && fy > 0.0)) {
    return Status(StatusCode::InvalidArgument, "focal lengths fx, fy must be positive");
  }
  if (!(std::isfinite(cx) && std::isfinite(cy))) {
    return Status(StatusCode::InvalidArgument, "principal point cx, cy must be finite");
  }
  return Status::ok();
}

Eigen::Vector3f Intrinsics::unproject(double u, double v, double depthMetres) const {
  return {static_cast<float>((u - cx) * depthMetres / fx),
          static_cast<float>((v - cy) * depthMetres / fy), static_cast<float>(depthMetres)};
}

Eigen::Vector2d Intrinsics::project(const Eigen::Vector3f& point) const {
  const double z = point.z();
  return {fx * point.x() / z + cx, fy * point.y() / z + cy};
}

DepthFrame::DepthFrame(Intrinsics intrinsics, std::vector<std::uint16_t> millimetres)
    : intrinsics_(intrinsics), millimetres_(std::move(millimetres)) {
  assert(millimetres_.size() == static_cast<std::size_t>(intrinsics_.width) *
                                    static_cast<std::size_t>(intrinsics_.height));
}

DepthFrame::DepthFrame(Intrinsics intrinsics)
    : intrinsics_(intrinsics),
      millimetres_(
          static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height),
          0) {}

std::int64_t DepthFrame::validPixelCount() const {
  return std::count_if(millimetres_.begin(), millimetres_.end(),
                       [](std::uint16_t d) { return d != 0; });
}

void depthToCloud(const DepthFrame& frame, std::vector<Eigen::Vector3f>& points,
                  const CloudOptions& options) {
  points.clear();
  const Intrinsics& k = frame.intrinsics();
  const int stride = std::max(1, options.stride);
  const auto minMm = static_cast<std::uint32_t>(std::max(0.0, options.minDepthMetres * 1000.0));
  const double maxMmD = std::min(options.maxDepthMetres * 1000.0, 65535.0);
  const auto maxMm = static_cast<std::uint32_t>(std::max(0.0, maxMmD));
  // Per-column and per-row factors turn the inner loop into two multiplies per point.
  std::vector<float> xFactor(static_cast<std::size_t>(k.width));
  for (int u = 0; u < k.width; ++u) {
    xFactor[static_cast<std::size_t>(u)] = static_cast<float>((u - k.cx) / k.fx);
  }
  points.reserve(static_cast<std::size_t>(frame.width() / stride) *
                 static_cast<std::size_t>(frame.height() / stride) / 2);
  const auto depth = frame.millimetres();
  for (int v = 0; v < k.height; v += stride) {
    const auto yFactor = static_cast<float>((v - k.cy) / k.fy);
    const std::uint16_t* row =
        depth.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width);
    for (int u = 0; u < k.width; u += stride) {
      const std::uint32_t mm = row[u];
      if (mm == 0 || mm < minMm || mm > maxMm) continue;
      const float z = static_cast<float>(mm) * 0.001F;
      points.emplace_back(xFactor[static_cast<std::size_t>(u)] * z, yFactor * z, z);
    }
  }
}

std::vector<Eigen::Vector3f> depthToCloud(const DepthFrame& frame, const CloudOptions& options) {
  std::vector<Eigen::Vector3f> points;
  depthToCloud(frame, points, options);
  return points;
}

}  // namespace segue
