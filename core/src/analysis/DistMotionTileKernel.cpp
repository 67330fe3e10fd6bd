#include "DistMotionTileKernel.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "KernelClones.h"

namespace segue::detail {
namespace {

// Vectorised over the columns j; the feature loop is unrolled at compile time.
template <int Features>
SEGUE_ALWAYS_INLINE void poseDistanceRowFixed(const float* __restrict point,
                                              const float* __restrict byCoordinate,
                                              std::size_t stride, std::int64_t count,
                                              float* __restrict out) {
  for (std::int64_t j = 0; j < count; ++j) {
    float sum = 0.0F;
    for (int k = 0; k < Features; ++k) {
      const float* x = byCoordinate + static_cast<std::size_t>(3 * k) * stride;
      const float dx = point[3 * k] - x[j];
      const float dy = point[3 * k + 1] - x[stride + static_cast<std::size_t>(j)];
      const float dz = point[3 * k + 2] - x[2 * stride + static_cast<std::size_t>(j)];
      sum += std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    out[j] = sum;
  }
}

// Any feature count: one pass over the row per feature.
SEGUE_ALWAYS_INLINE void poseDistanceRowAny(const float* __restrict point,
                                            const float* __restrict byCoordinate,
                                            std::size_t stride, int features, std::int64_t count,
                                            float* __restrict out) {
  std::fill(out, out + count, 0.0F);
  for (int k = 0; k < features; ++k) {
    const float* x = byCoordinate + static_cast<std::size_t>(3 * k) * stride;
    const float* y = x + stride;
    const float* z = y + stride;
    const float px = point[3 * k];
    const float py = point[3 * k + 1];
    const float pz = point[3 * k + 2];
    for (std::int64_t j = 0; j < count; ++j) {
      const float dx = px - x[j];
      const float dy = py - y[j];
      const float dz = pz - z[j];
      out[j] += std::sqrt(dx * dx + dy * dy + dz * dz);
    }
  }
}

// prefix[x + 1] = previous[x] + pose[x]: one step along every diagonal.
SEGUE_KERNEL_CLONES void advanceDiagonalSums(const double* __restrict previous,
                                             const float* __restrict pose, std::int64_t count,
                                             double* __restrict prefix) {
  prefix[0] = 0.0;
  for (std::int64_t x = 0; x < count; ++x) {
    prefix[x + 1] = previous[x] + static_cast<double>(pose[x]);
  }
}

// out[v] = (upper[v + 2N] - lower[v]) / 2N, NaN where the column is undefined.
SEGUE_KERNEL_CLONES void emitDistMotionRow(const double* __restrict upper,
                                           const double* __restrict lower, std::int64_t span,
                                           double scale, const float* __restrict colMask,
                                           std::int64_t count, float* __restrict out) {
  for (std::int64_t v = 0; v < count; ++v) {
    out[v] = static_cast<float>((upper[v + span] - lower[v]) * scale) * colMask[v];
  }
}

}  // namespace

SEGUE_KERNEL_CLONES void poseDistanceRow(const float* point, const float* byCoordinate,
                                         std::size_t coordinateStride, int features,
                                         std::int64_t count, float* out) {
  switch (features) {
    case 1:
      poseDistanceRowFixed<1>(point, byCoordinate, coordinateStride, count, out);
      break;
    case 2:
      poseDistanceRowFixed<2>(point, byCoordinate, coordinateStride, count, out);
      break;
    case 3:
      poseDistanceRowFixed<3>(point, byCoordinate, coordinateStride, count, out);
      break;
    case 4:
      poseDistanceRowFixed<4>(point, byCoordinate, coordinateStride, count, out);
      break;
    case 5:
      poseDistanceRowFixed<5>(point, byCoordinate, coordinateStride, count, out);
      break;
    case 6:
      poseDistanceRowFixed<6>(point, byCoordinate, coordinateStride, count, out);
      break;
    case 7:
      poseDistanceRowFixed<7>(point, byCoordinate, coordinateStride, count, out);
      break;
    case 8:
      poseDistanceRowFixed<8>(point, byCoordinate, coordinateStride, count, out);
      break;
    default:
      poseDistanceRowAny(point, byCoordinate, coordinateStride, features, count, out);
      break;
  }
}

void FeatureBlock::load(const PoseFeatures& clip, std::int64_t firstFrame,
                        std::int64_t frameCount) {
  features = clip.featureCount();
  count = frameCount;
  const auto coordinates = static_cast<std::size_t>(3 * features);
  const auto frames = static_cast<std::size_t>(frameCount);
  byCoordinate.resize(coordinates * frames);
  byFrame.resize(coordinates * frames);
  for (std::int64_t x = 0; x < frameCount; ++x) {
    const std::int64_t frame = firstFrame + x;
    const bool usable = frame >= 0 && frame < clip.frameCount() && clip.frameValid(frame);
    for (std::size_t c = 0; c < coordinates; ++c) {
      const float value =
          usable ? clip.coordinate(static_cast<int>(c / 3), static_cast<int>(c % 3))[frame] : 0.0F;
      byCoordinate[c * frames + static_cast<std::size_t>(x)] = value;
      byFrame[static_cast<std::size_t>(x) * coordinates + c] = value;
    }
  }
}

DistMotionTileKernel::DistMotionTileKernel(int featureCount, int window, std::int64_t maxTileRows,
                                           std::int64_t maxTileCols)
    : features_(featureCount), window_(window), maxTileCols_(maxTileCols) {
  const auto halo = static_cast<std::size_t>(2 * window);
  const auto extendedCols = static_cast<std::size_t>(maxTileCols) + halo;
  const auto coordinates = static_cast<std::size_t>(3 * featureCount);
  rows_.byCoordinate.reserve(coordinates * (static_cast<std::size_t>(maxTileRows) + halo));
  rows_.byFrame.reserve(coordinates * (static_cast<std::size_t>(maxTileRows) + halo));
  cols_.byCoordinate.reserve(coordinates * extendedCols);
  cols_.byFrame.reserve(coordinates * extendedCols);
  poseRow_.resize(extendedCols);
  prefix_.resize((halo + 1) * extendedCols);
  colMask_.resize(static_cast<std::size_t>(maxTileCols));
}

void DistMotionTileKernel::run(const PoseFeatures& a, std::int64_t rowBegin, std::int64_t rowCount,
                               const std::uint8_t* rowDefined, const PoseFeatures& b,
                               std::int64_t colBegin, std::int64_t colCount,
                               const std::uint8_t* colDefined, float* out, std::size_t outStride) {
  assert(colCount <= maxTileCols_);
  const int n = window_;
  const std::int64_t span = 2 * static_cast<std::int64_t>(n);
  // Extended row e is frame rowBegin - N + 1 + e; likewise for columns.
  const std::int64_t extendedRows = rowCount + span - 1;
  const std::int64_t extendedCols = colCount + span - 1;
  rows_.load(a, rowBegin - n + 1, extendedRows);
  cols_.load(b, colBegin - n + 1, extendedCols);
  for (std::int64_t v = 0; v < colCount; ++v) {
    colMask_[static_cast<std::size_t>(v)] =
        colDefined[colBegin + v] != 0 ? 1.0F : std::numeric_limits<float>::quiet_NaN();
  }

  // Ring slot of extended row e is (e + 1) mod (2N + 1); slot 0 starts as row -1, all zeros.
  const auto slots = static_cast<std::int64_t>(span + 1);
  const auto slotLength = static_cast<std::size_t>(extendedCols + 1);
  auto slot = [&](std::int64_t e) {
    return prefix_.data() + static_cast<std::size_t>((e + 1) % slots) * slotLength;
  };
  std::fill(prefix_.begin(), prefix_.begin() + static_cast<std::ptrdiff_t>(slotLength), 0.0);
  const double scale = 1.0 / static_cast<double>(span);
  const auto coordinates = static_cast<std::size_t>(3 * features_);

  for (std::int64_t e = 0; e < extendedRows; ++e) {
    poseDistanceRow(rows_.byFrame.data() + static_cast<std::size_t>(e) * coordinates,
                    cols_.byCoordinate.data(), static_cast<std::size_t>(extendedCols), features_,
                    extendedCols, poseRow_.data());
    advanceDiagonalSums(slot(e - 1), poseRow_.data(), extendedCols, slot(e));
    const std::int64_t u = e - span + 1;  // the output row this extended row completes
    if (u < 0) continue;
    float* outRow = out + static_cast<std::size_t>(u) * outStride;
    if (rowDefined[rowBegin + u] == 0) {
      std::fill(outRow, outRow + colCount, std::numeric_limits<float>::quiet_NaN());
      continue;
    }
    emitDistMotionRow(slot(e), slot(u - 1), span, scale, colMask_.data(), colCount, outRow);
  }
}

}  // namespace segue::detail
