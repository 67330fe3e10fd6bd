#pragma once
// The inner engine of the similarity matrices: DistMotion for one tile of frame pairs.
//
// DistPose is evaluated once per pair of the tile plus a halo of N frames on each side; then
// DistMotion(p, q) = (1/2N) * sum of DistPose along the diagonal (p + i, q + i), taken as the
// difference of two running sums per diagonal. So DistMotion costs O(1) per pair beyond DistPose,
// whatever the window. Running sums are double so that no drift builds up along a diagonal.
// Working memory is (2N + 1) rows of running sums plus the tile's features: it stays in cache.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "segue/analysis/PoseFeatures.h"

namespace segue::detail {

// One frame range of a clip copied for the kernel: invalid or out-of-range frames hold zeros
// (their results are masked to NaN afterwards, and NaN must not enter the running sums).
struct FeatureBlock {
  int features = 0;
  std::int64_t count = 0;
  std::vector<float> byCoordinate;  // (3K) x count: coordinate c of frame x at c * count + x
  std::vector<float> byFrame;       // count x (3K): the 3K coordinates of frame x together

  void load(const PoseFeatures& clip, std::int64_t firstFrame, std::int64_t frameCount);
};

class DistMotionTileKernel {
 public:
  DistMotionTileKernel(int featureCount, int window, std::int64_t maxTileRows,
                       std::int64_t maxTileCols);

  // DistMotion of rows [rowBegin, rowBegin + rowCount) of `a` against cols [colBegin,
  // colBegin + colCount) of `b`, row-major into `out` with `outStride` floats per row. NaN where
  // rowDefined[p] or colDefined[q] is 0 (definedWindowCentres of each whole clip).
  void run(const PoseFeatures& a, std::int64_t rowBegin, std::int64_t rowCount,
           const std::uint8_t* rowDefined, const PoseFeatures& b, std::int64_t colBegin,
           std::int64_t colCount, const std::uint8_t* colDefined, float* out,
           std::size_t outStride);

 private:
  int features_;
  int window_;
  std::int64_t maxTileCols_;
  FeatureBlock rows_;
  FeatureBlock cols_;
  std::vector<float> poseRow_;  // DistPose of one extended row against the extended cols
  std::vector<double> prefix_;  // (2N + 1) ring of running diagonal sums, each cols + 2N long
  std::vector<float> colMask_;  // 1 where the column is defined, NaN elsewhere
};

// Rows of the kernel, compiled for several instruction sets and picked at load time.
// DistPose of one frame (its 3K coordinates) against `count` frames stored by coordinate.
void poseDistanceRow(const float* point, const float* byCoordinate, std::size_t coordinateStride,
                     int features, std::int64_t count, float* out);

}  // namespace segue::detail
