#pragma once
// The two exemplar searches behind ExemplarReestimator (internal to the analysis area).
//
// Lower bound used by the pruned search: for a cell of points with centre m, radius r
// (every point within r of m) and count n, and any skeleton element set E (joints or bone
// segments), the triangle inequality gives, for each point p of the cell,
//   min_e |p - E_e| >= min_e |m - E_e| - r,
// so n * max(0, min_e |m - E_e| - r), summed over cells, bounds the score (a sum over points)
// from below. Replacing each element by a box that holds it in every exemplar of a block
// bounds the whole block at once. Bounds are deflated by a margin larger than the float
// rounding of either side, so pruning never drops an exemplar that the exact score would keep.

#include <cstdint>
#include <limits>
#include <vector>

#include "segue/analysis/FitAccuracy.h"

namespace segue::detail {

// Exemplar skeletons laid out for exact scores (one SkeletonGeometry each) and for bounds
// (structure of arrays over exemplars, and per block of consecutive exemplars a box per
// element: consecutive exemplars are near in time, so their boxes are tight).
class ExemplarPoolLayout {
 public:
  static constexpr int kBlockSize = 16;

  // All geometries must share element counts (complete skeletons of one joint set).
  ExemplarPoolLayout(std::vector<SkeletonGeometry> geometries, FitMeasure measure);

  std::int64_t size() const { return static_cast<std::int64_t>(geometries_.size()); }
  int elementCount() const { return elements_; }
  FitMeasure measure() const { return measure_; }
  const SkeletonGeometry& geometry(std::int64_t e) const {
    return geometries_[static_cast<std::size_t>(e)];
  }
  std::int64_t blockCount() const { return blocks_; }

  // Element k of exemplar e, SoA: index k * size() + e. For bones, (a, u, w) as in
  // SkeletonGeometry; for joints only a is used.
  std::vector<float> ax, ay, az, ux, uy, uz, w;
  // Box of element k over block b: index k * blockCount() + b.
  std::vector<float> boxLoX, boxLoY, boxLoZ, boxHiX, boxHiY, boxHiZ;

 private:
  std::vector<SkeletonGeometry> geometries_;
  FitMeasure measure_;
  int elements_ = 0;
  std::int64_t blocks_ = 0;
};

// Points grouped into cubic cells: centre (centroid), radius and count per cell, SoA. The
// arrays are padded with zeros to a multiple of kPadding entries; size() is the cell count.
struct CellSummary {
  static constexpr std::size_t kPadding = 32;
  std::vector<float> cx, cy, cz, radius, count;
  std::size_t cells = 0;
  std::size_t size() const { return cells; }
};

// Reusable buffers of one search thread; grown on demand, never shrunk.
struct SearchScratch {
  std::vector<std::uint64_t> slotKey;
  std::vector<std::int32_t> slotCell;
  std::vector<std::int32_t> pointCell;
  std::vector<double> sumX, sumY, sumZ;
  CellSummary coarse, fine;
  std::vector<float> blockBound;
  std::vector<std::pair<float, std::int32_t>> blockOrder;
  std::vector<float> nearest;     // per block of exemplars: nearest squared box distance
  std::vector<float> second;      // second-nearest squared box distance
  std::vector<float> nearestFar;  // blocks: far distance of the nearest box
};

void buildCellSummary(PointSetView points, double cellMetres, SearchScratch& scratch,
                      CellSummary& out);

struct SearchCounters {
  std::int64_t coarseBounds = 0;
  std::int64_t fineBounds = 0;
  std::int64_t exactScores = 0;
  std::int64_t abandonedScores = 0;
};

struct SearchOutcome {
  std::int64_t exemplar = -1;  // index into the pool; -1 when the pool is empty
  double sum = std::numeric_limits<double>::infinity();
};

// Scores every exemplar in pool order; the lowest sum wins, ties to the lowest index.
SearchOutcome searchBruteForce(PointSetView query, const ExemplarPoolLayout& pool);

struct PrunedSearchOptions {
  double coarseCellMetres = 0.25;
  double fineCellMetres = 0.06;
};

// Same answer as searchBruteForce. `hint` (an exemplar likely to score well, e.g. the one the
// previous frame took; -1 for none) is scored first so that pruning starts tight.
SearchOutcome searchPruned(PointSetView query, const ExemplarPoolLayout& pool,
                           const PrunedSearchOptions& options, std::int64_t hint,
                           SearchScratch& scratch, SearchCounters& counters);

}  // namespace segue::detail
