// Best pair and local minima of a DistMotion field, from whole fields or streamed tiles.

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "segue/analysis/TransitionEdges.h"

namespace segue {
namespace {

// The smallest float at or above `threshold`: for every float v, v < it exactly when
// v < threshold, so the scans compare floats (vectorisable) with the double's meaning.
float floatThreshold(double threshold) {
  auto rounded = static_cast<float>(threshold);
  if (static_cast<double>(rounded) < threshold) {
    rounded = std::nextafter(rounded, std::numeric_limits<float>::infinity());
  }
  return rounded;
}

// The smallest value of a row; NaN entries are skipped. MINPS(v, m) is v < m ? v : m, the
// same NaN-skipping rule as the scalar tail; compilers do not vectorise this reduction on
// their own without fast-math.
float rowMinimum(const float* row, std::int64_t count) {
  float minimum = std::numeric_limits<float>::infinity();
  std::int64_t j = 0;
#if defined(__SSE2__)
  __m128 m0 = _mm_set1_ps(minimum);
  __m128 m1 = m0;
  for (; j + 8 <= count; j += 8) {
    m0 = _mm_min_ps(_mm_loadu_ps(row + j), m0);
    m1 = _mm_min_ps(_mm_loadu_ps(row + j + 4), m1);
  }
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, _mm_min_ps(m0, m1));
  for (const float lane : lanes)
    minimum = lane < minimum ? lane : minimum;
#endif
  for (; j < count; ++j)
    minimum = row[j] < minimum ? row[j] : minimum;
  return minimum;
}

// beats() inlined for the scans: (cost, row, col) ordered lexicographically.
inline bool beatsCell(float cost, std::int64_t row, std::int64_t col,
                      const TransitionCandidate& cell) {
  if (cost != cell.cost) return cost < cell.cost;  // NaN: false either way
  return row != cell.row ? row < cell.row : col < cell.col;
}

// The rectangle of a tile, as half-open index ranges.
struct TileBounds {
  std::int64_t rowBegin;
  std::int64_t rowEnd;
  std::int64_t colBegin;
  std::int64_t colEnd;
};

// True when the (2r+1)^2 neighbourhood of (i, j), clipped to the field, reaches outside the
// tile: then part of the decision needs another tile's values.
bool neighbourhoodLeavesTile(std::int64_t i, std::int64_t j, int radius, const TileBounds& tile,
                             std::int64_t rows, std::int64_t cols) {
  return (i - radius < tile.rowBegin && tile.rowBegin > 0) ||
         (i + radius >= tile.rowEnd && tile.rowEnd < rows) ||
         (j - radius < tile.colBegin && tile.colBegin > 0) ||
         (j + radius >= tile.colEnd && tile.colEnd < cols);
}

// True when no defined entry of `tile` within `radius` of (i, j) beats it.
bool minimalWithinTile(const SimilarityTile& tile, const TransitionCandidate& cell, int radius) {
  const std::int64_t rowFirst = std::max(cell.row - radius, tile.rowBegin);
  const std::int64_t rowLast = std::min(cell.row + radius, tile.rowBegin + tile.rowCount - 1);
  const std::int64_t colFirst = std::max(cell.col - radius, tile.colBegin);
  const std::int64_t colLast = std::min(cell.col + radius, tile.colBegin + tile.colCount - 1);
  for (std::int64_t i = rowFirst; i <= rowLast; ++i) {
    const float* row = tile.values + static_cast<std::size_t>(i - tile.rowBegin) *
                                         static_cast<std::size_t>(tile.colCount);
    for (std::int64_t j = colFirst; j <= colLast; ++j) {
      const float value = row[j - tile.colBegin];
      // Most rejections are a strictly smaller neighbour; ties need the index order.
      if (value < cell.cost) return false;
      if (value == cell.cost && (i != cell.row || j != cell.col) && beatsCell(value, i, j, cell)) {
        return false;
      }
    }
  }
  return true;
}

// The cheapest maxCount (all when 0) in beats() order; beats() is a total order, so the first
// maxCount are the same however they are found. Capacity goes with the rest: a corpus holds the
// kept candidates of every clip pair at once.
void sortAndTruncate(std::vector<TransitionCandidate>& candidates, int maxCount) {
  if (maxCount > 0 && candidates.size() > static_cast<std::size_t>(maxCount)) {
    const auto kept = static_cast<std::ptrdiff_t>(maxCount);
    std::partial_sort(candidates.begin(), candidates.begin() + kept, candidates.end(), beats);
    candidates.resize(static_cast<std::size_t>(maxCount));
    candidates.shrink_to_fit();
  } else {
    std::sort(candidates.begin(), candidates.end(), beats);
  }
}

}  // namespace

const char* toString(TransitionMode mode) {
  switch (mode) {
    case TransitionMode::BestPair:
      return "best_pair";
    case TransitionMode::AllLocalMinima:
      return "all_local_minima";
  }
  return "best_pair";
}

bool beats(const TransitionCandidate& a, const TransitionCandidate& b) {
  return beatsCell(a.cost, a.row, a.col, b);
}

Status TransitionOptions::validate() const {
  if (!(threshold > 0.0)) {
    return Status(StatusCode::InvalidArgument,
                  "transition threshold must be a positive DistMotion in metres, got " +
                      std::to_string(threshold));
  }
  if (window < 1) {
    return Status(StatusCode::InvalidArgument,
                  "DistMotion window must be at least 1 frame, got " + std::to_string(window));
  }
  if (neighbourhoodRadius < 1 || neighbourhoodRadius > 1000) {
    return Status(StatusCode::InvalidArgument,
                  "local-minimum neighbourhood radius must lie in 1..1000 frames, got " +
                      std::to_string(neighbourhoodRadius));
  }
  if (maxEdgesPerPair < 0) {
    return Status(StatusCode::InvalidArgument,
                  "maximum edges per clip pair must be 0 (all) or more, got " +
                      std::to_string(maxEdgesPerPair));
  }
  if (tileSize < 1) {
    return Status(StatusCode::InvalidArgument,
                  "tile size must be at least 1, got " + std::to_string(tileSize));
  }
  return Status::ok();
}

struct TransitionCandidateSearch::State {
  std::int64_t rows = 0;
  std::int64_t cols = 0;
  TransitionOptions options;
  std::mutex mutex;
  std::optional<TransitionCandidate> best;            // BestPair
  std::vector<TransitionCandidate> confirmedMinima;   // neighbourhood inside its tile
  std::vector<TransitionCandidate> borderCandidates;  // minimal within the tile, not yet decided
  std::vector<TransitionCandidate> edgeBandCells;     // below threshold, near a tile edge
};

TransitionCandidateSearch::TransitionCandidateSearch(std::int64_t rows, std::int64_t cols,
                                                     const TransitionOptions& options)
    : state_(std::make_unique<State>()) {
  state_->rows = rows;
  state_->cols = cols;
  state_->options = options;
}

TransitionCandidateSearch::~TransitionCandidateSearch() = default;

void TransitionCandidateSearch::consume(const SimilarityTile& tile) {
  const State& s = *state_;
  const float threshold = floatThreshold(s.options.threshold);
  const TileBounds bounds{tile.rowBegin, tile.rowBegin + tile.rowCount, tile.colBegin,
                          tile.colBegin + tile.colCount};
  const auto rowOf = [&tile](std::int64_t i) {
    return tile.values +
           static_cast<std::size_t>(i - tile.rowBegin) * static_cast<std::size_t>(tile.colCount);
  };

  if (s.options.mode == TransitionMode::BestPair) {
    // Rows in order and the first column holding a row's minimum: ties resolve to the lowest
    // (row, col), as beats() orders them.
    std::optional<TransitionCandidate> tileBest;
    for (std::int64_t i = bounds.rowBegin; i < bounds.rowEnd; ++i) {
      const float* row = rowOf(i);
      const float minimum = rowMinimum(row, tile.colCount);
      if (!(minimum < threshold) || (tileBest && !(minimum < tileBest->cost))) continue;
      const std::int64_t j = std::find(row, row + tile.colCount, minimum) - row;
      tileBest = TransitionCandidate{i, bounds.colBegin + j, minimum};
    }
    if (!tileBest) return;
    std::lock_guard lock(state_->mutex);
    if (!state_->best || beats(*tileBest, *state_->best)) state_->best = tileBest;
    return;
  }

  const int radius = s.options.neighbourhoodRadius;
  std::vector<TransitionCandidate> confirmed;
  std::vector<TransitionCandidate> border;
  std::vector<TransitionCandidate> band;
  const auto visitCell = [&](std::int64_t i, std::int64_t c, float value) {
    const std::int64_t j = bounds.colBegin + c;
    const TransitionCandidate cell{i, j, value};
    // Only below-threshold cells can beat a candidate (a candidate is below the threshold
    // itself), so they are all another tile may need from this one.
    const bool nearEdge = neighbourhoodLeavesTile(i, j, radius, bounds, s.rows, s.cols);
    if (nearEdge) band.push_back(cell);
    if (!minimalWithinTile(tile, cell, radius)) return;
    (nearEdge ? border : confirmed).push_back(cell);
  };
  for (std::int64_t i = bounds.rowBegin; i < bounds.rowEnd; ++i) {
    const float* row = rowOf(i);
    // Below-threshold cells are rare: most rows are passed over by one vectorised minimum.
    if (!(rowMinimum(row, tile.colCount) < threshold)) continue;
    for (std::int64_t c = 0; c < tile.colCount; ++c) {
      if (row[c] < threshold) visitCell(i, c, row[c]);
    }
  }
  if (confirmed.empty() && border.empty() && band.empty()) return;
  std::lock_guard lock(state_->mutex);
  state_->confirmedMinima.insert(state_->confirmedMinima.end(), confirmed.begin(), confirmed.end());
  state_->borderCandidates.insert(state_->borderCandidates.end(), border.begin(), border.end());
  state_->edgeBandCells.insert(state_->edgeBandCells.end(), band.begin(), band.end());
}

std::size_t TransitionCandidateSearch::retainedCells() const {
  std::lock_guard lock(state_->mutex);
  return state_->confirmedMinima.size() + state_->borderCandidates.size() +
         state_->edgeBandCells.size() + (state_->best ? 1 : 0);
}

std::vector<TransitionCandidate> TransitionCandidateSearch::finish() {
  State& s = *state_;
  std::lock_guard lock(s.mutex);
  if (s.options.mode == TransitionMode::BestPair) {
    if (!s.best) return {};
    return {*s.best};
  }

  // A border candidate survived its own tile; across the edge only the kept band cells can
  // beat it (everything else there is at or above the threshold, or undefined).
  std::unordered_map<std::int64_t, float> band;
  band.reserve(s.edgeBandCells.size());
  for (const TransitionCandidate& cell : s.edgeBandCells)
    band.emplace(cell.row * s.cols + cell.col, cell.cost);
  const int radius = s.options.neighbourhoodRadius;
  std::vector<TransitionCandidate> minima = std::move(s.confirmedMinima);
  for (const TransitionCandidate& candidate : s.borderCandidates) {
    bool minimal = true;
    for (std::int64_t i = std::max<std::int64_t>(candidate.row - radius, 0);
         minimal && i <= std::min(candidate.row + radius, s.rows - 1); ++i) {
      for (std::int64_t j = std::max<std::int64_t>(candidate.col - radius, 0);
           j <= std::min(candidate.col + radius, s.cols - 1); ++j) {
        if (i == candidate.row && j == candidate.col) continue;
        const auto found = band.find(i * s.cols + j);
        if (found != band.end() && beats(TransitionCandidate{i, j, found->second}, candidate)) {
          minimal = false;
          break;
        }
      }
    }
    if (minimal) minima.push_back(candidate);
  }
  s.borderCandidates.clear();
  s.edgeBandCells.clear();
  sortAndTruncate(minima, s.options.maxEdgesPerPair);
  return minima;
}

std::vector<TransitionCandidate> findTransitionCandidates(const SimilarityTile& wholeField,
                                                          const TransitionOptions& options) {
  std::vector<TransitionCandidate> found;
  const std::int64_t rowEnd = wholeField.rowBegin + wholeField.rowCount;
  const std::int64_t colEnd = wholeField.colBegin + wholeField.colCount;
  for (std::int64_t i = wholeField.rowBegin; i < rowEnd; ++i) {
    for (std::int64_t j = wholeField.colBegin; j < colEnd; ++j) {
      const float value = wholeField.at(i, j);
      if (!(static_cast<double>(value) < options.threshold)) continue;  // false for NaN
      const TransitionCandidate cell{i, j, value};
      if (options.mode == TransitionMode::BestPair) {
        if (found.empty()) {
          found.push_back(cell);
        } else if (beats(cell, found.front())) {
          found.front() = cell;
        }
      } else if (minimalWithinTile(wholeField, cell, options.neighbourhoodRadius)) {
        found.push_back(cell);
      }
    }
  }
  sortAndTruncate(found, options.mode == TransitionMode::BestPair ? 1 : options.maxEdgesPerPair);
  return found;
}

std::vector<TransitionCandidate> findTransitionCandidates(const SimilarityMatrix& matrix,
                                                          const TransitionOptions& options) {
  const SimilarityTile whole{.rowBegin = 0,
                             .colBegin = 0,
                             .rowCount = matrix.rows(),
                             .colCount = matrix.cols(),
                             .values = matrix.values().data()};
  return findTransitionCandidates(whole, options);
}

}  // namespace segue
