#pragma once
// Point clouds on disk: PCD (PCL's format, any of its encodings) and PLY, read and written
// with PCL's own I/O. Only x, y, z are kept; points without a reading (NaN) are dropped.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "segue/util/Status.h"

namespace segue {

struct PointCloudData {
  std::vector<Eigen::Vector3f> points;  // finite points, in file order
  int width = 0;                        // as stored: organised clouds have height > 1
  int height = 0;
  std::int64_t storedPoints = 0;  // including those without a reading
};

// By extension: .pcd or .ply.
Result<PointCloudData> readPointCloudFile(const std::filesystem::path& file);
// Binary PCD or binary little-endian PLY, by extension.
Status writePointCloudFile(const std::filesystem::path& file,
                           const std::vector<Eigen::Vector3f>& points);
// The same with a colour per point (r, g, b; as many as points), stored as PCL's rgb field.
Status writePointCloudFile(const std::filesystem::path& file,
                           const std::vector<Eigen::Vector3f>& points,
                           std::span<const std::array<std::uint8_t, 3>> colours);

}  // namespace segue
