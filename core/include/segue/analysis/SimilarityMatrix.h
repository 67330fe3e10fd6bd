#pragma once
// DistMotion between every frame pair of two clips (or a clip and itself), float32, with a
// tiled mode for clips too large to hold N x N: tiles stream to a visitor that keeps only what
// it needs (motion-graph candidates, a min-pooled overview for display).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

struct SimilarityOptions {
  int window = parameter_defaults::kSimilarityWindow;  // N of eq. 3
  // Tile edge for the streamed computation; the full matrix is tiled the same way. 512 keeps a
  // tile (1 MiB) in a core's L2 while the visitor reads it: about 20 % faster than 1024 on the
  // benchmark machine (docs/benchmarks.md).
  int tileSize = 512;
  // computeSimilarityMatrix refuses a matrix larger than this (use the tiled visitor instead).
  std::size_t maxMatrixBytes = std::size_t{8} << 30U;
  // When >= 0, visitSimilarityTiles visits only tiles holding a pair with |p - q| <= maxLag
  // (self-loop searches need only a band around the diagonal).
  std::int64_t maxLag = -1;
  Status validate() const;
};

// Row-major rows x cols. Entries whose window leaves either clip are NaN ("not a candidate").
class SimilarityMatrix {
 public:
  SimilarityMatrix() = default;
  SimilarityMatrix(std::int64_t rows, std::int64_t cols, int window);

  std::int64_t rows() const { return rows_; }
  std::int64_t cols() const { return cols_; }
  int window() const { return window_; }
  float at(std::int64_t i, std::int64_t j) const {
    return values_[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols_) +
                   static_cast<std::size_t>(j)];
  }
  float& at(std::int64_t i, std::int64_t j) {
    return values_[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols_) +
                   static_cast<std::size_t>(j)];
  }
  const std::vector<float>& values() const { return values_; }
  std::vector<float>& values() { return values_; }
  // First and last index (inclusive) of rows/cols where DistMotion is defined.
  std::int64_t firstDefined() const { return window_ - 1; }
  std::int64_t lastDefinedRow() const { return rows_ - window_ - 1; }
  std::int64_t lastDefinedCol() const { return cols_ - window_ - 1; }

 private:
  std::int64_t rows_ = 0;
  std::int64_t cols_ = 0;
  int window_ = 5;
  std::vector<float> values_;
};

// One computed block of the matrix: rows [rowBegin, rowBegin + rowCount), likewise cols,
// row-major with stride colCount. Valid only during the visitor call.
struct SimilarityTile {
  std::int64_t rowBegin = 0;
  std::int64_t colBegin = 0;
  std::int64_t rowCount = 0;
  std::int64_t colCount = 0;
  const float* values = nullptr;
  float at(std::int64_t i, std::int64_t j) const {
    return values[static_cast<std::size_t>(i - rowBegin) * static_cast<std::size_t>(colCount) +
                  static_cast<std::size_t>(j - colBegin)];
  }
};
// Called from worker threads, possibly concurrently: visitors must be thread-safe.
using SimilarityTileVisitor = std::function<void(const SimilarityTile&)>;

// The whole matrix (memory rows x cols x 4 bytes).
Result<SimilarityMatrix> computeSimilarityMatrix(const PoseFeatures& a, const PoseFeatures& b,
                                                 const SimilarityOptions& options,
                                                 const ProgressReporter& progress = {});

// Streams tiles in memory bounded by threads x tileSize^2 floats. With `selfSimilarity`
// (a == b) only tiles on or above the diagonal are visited (the matrix is symmetric).
Status visitSimilarityTiles(const PoseFeatures& a, const PoseFeatures& b,
                            const SimilarityOptions& options, bool selfSimilarity,
                            const SimilarityTileVisitor& visitor,
                            const ProgressReporter& progress = {});

// Direct evaluation of eq. 3 pair by pair: the reference the fast paths are tested against.
SimilarityMatrix computeSimilarityMatrixReference(const PoseFeatures& a, const PoseFeatures& b,
                                                  int window);

}  // namespace segue
