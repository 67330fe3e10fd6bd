#pragma once
// A min-pooled picture of a similarity matrix too large to hold: at most maxCells x maxCells
// cells, each the smallest defined DistMotion of its block of frame pairs. Fed tile by tile by
// visitSimilarityTiles, so a 1-hour capture is displayed in constant memory; the minimum (not
// the mean) keeps the narrow low valleys that self-loops and transitions come from.

#include <cstdint>
#include <mutex>
#include <vector>

#include "segue/analysis/SimilarityMatrix.h"
#include "segue/util/Status.h"

namespace segue {

class SimilarityOverview {
 public:
  // A rows x cols matrix in blocks of ceil(rows / maxCells) x ceil(cols / maxCells) frames.
  // `mirrored`: the tiles come from a self-similarity visit (upper triangle only); each is also
  // entered transposed so that the overview is the whole symmetric matrix (needs rows == cols).
  static Result<SimilarityOverview> create(std::int64_t rows, std::int64_t cols,
                                           std::int64_t maxCells, bool mirrored);

  std::int64_t rows() const { return rows_; }  // frames, as the full matrix
  std::int64_t cols() const { return cols_; }
  std::int64_t blockRows() const { return blockRows_; }  // frames per cell
  std::int64_t blockCols() const { return blockCols_; }
  std::int64_t cellRows() const { return cellRows_; }
  std::int64_t cellCols() const { return cellCols_; }
  bool mirrored() const { return mirrored_; }
  // Cell (i, j) covers frames [i * blockRows, (i + 1) * blockRows) x likewise; NaN where no
  // pair of the block is defined (or none was visited).
  float at(std::int64_t i, std::int64_t j) const {
    return cells_[static_cast<std::size_t>(i) * static_cast<std::size_t>(cellCols_) +
                  static_cast<std::size_t>(j)];
  }
  // Row-major cellRows x cellCols.
  const std::vector<float>& values() const { return cells_; }

  // Folds one tile in; safe to call from several threads at once.
  void add(const SimilarityTile& tile);
  // A visitor that calls add(); the overview must outlive the visit.
  SimilarityTileVisitor visitor();

  SimilarityOverview(SimilarityOverview&& other) noexcept;
  SimilarityOverview& operator=(SimilarityOverview&& other) noexcept;
  SimilarityOverview(const SimilarityOverview&) = delete;
  SimilarityOverview& operator=(const SimilarityOverview&) = delete;
  ~SimilarityOverview() = default;

 private:
  SimilarityOverview() = default;
  std::int64_t rows_ = 0;
  std::int64_t cols_ = 0;
  std::int64_t blockRows_ = 1;
  std::int64_t blockCols_ = 1;
  std::int64_t cellRows_ = 0;
  std::int64_t cellCols_ = 0;
  bool mirrored_ = false;
  std::vector<float> cells_;
  std::mutex mutex_;  // guards cells_ while tiles are folded in
};

// The overview of `a` against `b`, computed tile by tile. When both are the same object it is a
// self-similarity: only tiles on or above the diagonal are computed, and mirrored.
Result<SimilarityOverview> computeSimilarityOverview(const PoseFeatures& a, const PoseFeatures& b,
                                                     const SimilarityOptions& options,
                                                     std::int64_t maxCells,
                                                     const ProgressReporter& progress = {});

}  // namespace segue
