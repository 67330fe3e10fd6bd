#include "segue/analysis/SimilarityOverview.h"

#include <algorithm>
#include <limits>
#include <string>
#include "segue/util/MemoryBudget.h"

namespace segue {

Result<SimilarityOverview> SimilarityOverview::create(std::int64_t rows, std::int64_t cols,
                                                      std::int64_t maxCells, bool mirrored) {
  if (rows < 1 || cols < 1) {
    return Status(StatusCode::InvalidArgument, "an overview needs at least one row and column");
  }
  if (maxCells < 1 || maxCells > 65536) {
    return Status(StatusCode::InvalidArgument,
                  "overview size must be in 1 .. 65536 cells, got " + std::to_string(maxCells));
  }
  if (mirrored && rows != cols) {
    return Status(StatusCode::InvalidArgument,
                  "a mirrored (self-similarity) overview must be square");
  }
  SimilarityOverview overview;
  overview.rows_ = rows;
  overview.cols_ = cols;
  overview.blockRows_ = (rows + maxCells - 1) / maxCells;
  overview.blockCols_ = (cols + maxCells - 1) / maxCells;
  overview.cellRows_ = (rows + overview.blockRows_ - 1) / overview.blockRows_;
  overview.cellCols_ = (cols + overview.blockCols_ - 1) / overview.blockCols_;
  overview.mirrored_ = mirrored;
  const Status fits = checkMemoryFits(static_cast<double>(overview.cellRows_) *
                                          static_cast<double>(overview.cellCols_) * sizeof(float),
                                      "an overview of " + std::to_string(overview.cellRows_) +
                                          " x " + std::to_string(overview.cellCols_) + " cells",
                                      "ask for fewer cells (--overview K)");
  if (!fits) return fits;
  overview.cells_.assign(
      static_cast<std::size_t>(overview.cellRows_) * static_cast<std::size_t>(overview.cellCols_),
      std::numeric_limits<float>::quiet_NaN());
  return overview;
}

SimilarityOverview::SimilarityOverview(SimilarityOverview&& other) noexcept
    : rows_(other.rows_),
      cols_(other.cols_),
      blockRows_(other.blockRows_),
      blockCols_(other.blockCols_),
      cellRows_(other.cellRows_),
      cellCols_(other.cellCols_),
      mirrored_(other.mirrored_),
      cells_(std::move(other.cells_)) {}

SimilarityOverview& SimilarityOverview::operator=(SimilarityOverview&& other) noexcept {
  rows_ = other.rows_;
  cols_ = other.cols_;
  blockRows_ = other.blockRows_;
  blockCols_ = other.blockCols_;
  cellRows_ = other.cellRows_;
  cellCols_ = other.cellCols_;
  mirrored_ = other.mirrored_;
  cells_ = std::move(other.cells_);
  return *this;
}

namespace {
// NaN-ignoring minimum: a NaN candidate never replaces a value, a value replaces a NaN.
inline float minIgnoringNaN(float current, float candidate) {
  return candidate < current || current != current ? candidate : current;
}
}  // namespace

void SimilarityOverview::add(const SimilarityTile& tile) {
  // Minima of the cells this tile touches, gathered without the lock.
  const std::int64_t firstCellRow = tile.rowBegin / blockRows_;
  const std::int64_t lastCellRow = (tile.rowBegin + tile.rowCount - 1) / blockRows_;
  const std::int64_t firstCellCol = tile.colBegin / blockCols_;
  const std::int64_t lastCellCol = (tile.colBegin + tile.colCount - 1) / blockCols_;
  const std::int64_t localCols = lastCellCol - firstCellCol + 1;
  constexpr float kNone = std::numeric_limits<float>::infinity();
  thread_local std::vector<float> local;
  thread_local std::vector<float> columnMin;  // per column, over the rows of one cell row
  local.assign(static_cast<std::size_t>((lastCellRow - firstCellRow + 1) * localCols), kNone);
  columnMin.assign(static_cast<std::size_t>(tile.colCount), kNone);
  // Folds columnMin into the cells of one cell row, then clears it.
  auto flush = [&](std::int64_t cellRow) {
    float* cells = local.data() + static_cast<std::size_t>((cellRow - firstCellRow) * localCols);
    for (std::int64_t cell = firstCellCol; cell <= lastCellCol; ++cell) {
      const std::int64_t begin = std::max(cell * blockCols_, tile.colBegin) - tile.colBegin;
      const std::int64_t end =
          std::min((cell + 1) * blockCols_, tile.colBegin + tile.colCount) - tile.colBegin;
      float lowest = kNone;
      for (std::int64_t j = begin; j < end; ++j) {
        lowest = std::min(lowest, columnMin[static_cast<std::size_t>(j)]);
      }
      cells[cell - firstCellCol] = lowest;
    }
    std::fill(columnMin.begin(), columnMin.end(), kNone);
  };
  std::int64_t cellRow = firstCellRow;
  for (std::int64_t r = 0; r < tile.rowCount; ++r) {
    if ((tile.rowBegin + r) / blockRows_ != cellRow) {
      flush(cellRow);
      cellRow = (tile.rowBegin + r) / blockRows_;
    }
    const float* row =
        tile.values + static_cast<std::size_t>(r) * static_cast<std::size_t>(tile.colCount);
    float* lowest = columnMin.data();
    // `v < m ? v : m` skips NaN and vectorises over the whole row to a min instruction.
    for (std::int64_t j = 0; j < tile.colCount; ++j)
      lowest[j] = row[j] < lowest[j] ? row[j] : lowest[j];
  }
  flush(cellRow);
  std::lock_guard lock(mutex_);
  for (std::int64_t i = firstCellRow; i <= lastCellRow; ++i) {
    for (std::int64_t j = firstCellCol; j <= lastCellCol; ++j) {
      const float lowest =
          local[static_cast<std::size_t>((i - firstCellRow) * localCols + (j - firstCellCol))];
      if (lowest == std::numeric_limits<float>::infinity()) continue;  // nothing defined
      float& cell = cells_[static_cast<std::size_t>(i * cellCols_ + j)];
      cell = minIgnoringNaN(cell, lowest);
      if (mirrored_) {
        float& mirror = cells_[static_cast<std::size_t>(j * cellCols_ + i)];
        mirror = minIgnoringNaN(mirror, lowest);
      }
    }
  }
}

SimilarityTileVisitor SimilarityOverview::visitor() {
  return [this](const SimilarityTile& tile) { add(tile); };
}

Result<SimilarityOverview> computeSimilarityOverview(const PoseFeatures& a, const PoseFeatures& b,
                                                     const SimilarityOptions& options,
                                                     std::int64_t maxCells,
                                                     const ProgressReporter& progress) {
  const bool self = &a == &b;
  Result<SimilarityOverview> overview =
      SimilarityOverview::create(a.frameCount(), b.frameCount(), maxCells, self);
  if (!overview) return overview.status();
  SEGUE_RETURN_IF_ERROR(visitSimilarityTiles(a, b, options, self, overview->visitor(), progress));
  return overview;
}

}  // namespace segue
