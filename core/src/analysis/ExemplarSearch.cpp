#include "ExemplarSearch.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "KernelClones.h"

namespace segue::detail {
namespace {

// Float rounding of a bound and of an exact score each stay far below these (about 1e-6
// relative and a few micrometres per point); the margin costs no measurable pruning.
constexpr double kRelativeMargin = 1.0e-4;
constexpr double kPerPointMargin = 2.0e-5;

SEGUE_ALWAYS_INLINE double deflate(double bound, std::size_t points) {
  return bound * (1.0 - kRelativeMargin) - static_cast<double>(points) * kPerPointMargin;
}

SEGUE_ALWAYS_INLINE float pointSegmentSquared(float mx, float my, float mz, float ax, float ay,
                                              float az, float ux, float uy, float uz, float w) {
  const float px = mx - ax;
  const float py = my - ay;
  const float pz = mz - az;
  const float t = std::clamp((px * ux + py * uy + pz * uz) * w, 0.0F, 1.0F);
  const float dx = px - t * ux;
  const float dy = py - t * uy;
  const float dz = pz - t * uz;
  return dx * dx + dy * dy + dz * dz;
}

SEGUE_ALWAYS_INLINE float boxSquared(float mx, float my, float mz, float loX, float loY, float loZ,
                                     float hiX, float hiY, float hiZ) {
  const float dx = std::max(std::max(loX - mx, mx - hiX), 0.0F);
  const float dy = std::max(std::max(loY - my, my - hiY), 0.0F);
  const float dz = std::max(std::max(loZ - mz, mz - hiZ), 0.0F);
  return dx * dx + dy * dy + dz * dz;
}

// Keeps the smallest and second-smallest of the values seen (branch-free, vectorises).
SEGUE_ALWAYS_INLINE void keepTwoSmallest(float value, float& first, float& second) {
  second = std::min(second, std::max(first, value));
  first = std::min(first, value);
}

// Lower bound of the score of one cell's points from the nearest and second-nearest squared
// distances of its centre m to the skeleton's elements. When every point within r of m has
// the same nearest element (d2 - d1 >= 2r: each element's distance moves by at most r over the
// cell), the cell's sum is a sum of distances to one convex set, so by Jensen's inequality it
// is at least n * d1 (m is the points' centroid). Otherwise the triangle inequality gives
// n * max(0, d1 - r). Jensen's bound loses only the second-order spread of the points, the
// triangle bound up to r per point; the small guard keeps float rounding of d1 and d2 from
// passing a cell that straddles two elements.
constexpr float kStraddleGuard = 1.0e-5F;
SEGUE_ALWAYS_INLINE float cellBound(float nearestSquared, float secondSquared, float radius,
                                    float count) {
  const float d1 = std::sqrt(nearestSquared);
  const float d2 = std::sqrt(secondSquared);
  // A select, not a branch, so that loops over cells or exemplars vectorise.
  const float straddles = static_cast<float>(d2 - d1 < 2.0F * radius + kStraddleGuard);
  const float slack = straddles * radius;
  return count * std::max(0.0F, d1 - slack);
}

inline std::uint64_t cellKey(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  constexpr std::int64_t kBias = 1 << 20;  // cells up to 2^20 edges from the origin
  return (static_cast<std::uint64_t>(ix + kBias) << 42U) |
         (static_cast<std::uint64_t>(iy + kBias) << 21U) | static_cast<std::uint64_t>(iz + kBias);
}

constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};

// Bound of one exemplar from the cells. Cells are taken in groups whose nearest and
// second-nearest distances stay in registers while the elements are the inner loop (as
// fitDistanceSum does with points).
SEGUE_KERNEL_CLONES double fineBound(const CellSummary& cells, const SkeletonGeometry& skeleton,
                                     FitMeasure measure) {
  constexpr std::size_t kGroup = CellSummary::kPadding;
  const bool joints = measure == FitMeasure::NearestJoint;
  const float* jointXyz = skeleton.jointXyz().data();
  const float* start = skeleton.boneStart().data();
  const float* direction = skeleton.boneDirection().data();
  const float* inverse = skeleton.boneInverseLengthSquared().data();
  const int elements = joints ? skeleton.jointCount() : skeleton.boneCount();
  double bound = 0.0;
  for (std::size_t begin = 0; begin < cells.size(); begin += kGroup) {
    const std::size_t count = std::min(kGroup, cells.size() - begin);
    const float* cx = cells.cx.data() + begin;
    const float* cy = cells.cy.data() + begin;
    const float* cz = cells.cz.data() + begin;
    float nearest[kGroup];
    float second[kGroup];
    std::fill(nearest, nearest + kGroup, std::numeric_limits<float>::infinity());
    std::fill(second, second + kGroup, std::numeric_limits<float>::infinity());
    for (int k = 0; k < elements; ++k) {
      if (joints) {
        const float ax = jointXyz[3 * k], ay = jointXyz[3 * k + 1], az = jointXyz[3 * k + 2];
        for (std::size_t c = 0; c < kGroup; ++c) {
          const float dx = cx[c] - ax;
          const float dy = cy[c] - ay;
          const float dz = cz[c] - az;
          keepTwoSmallest(dx * dx + dy * dy + dz * dz, nearest[c], second[c]);
        }
      } else {
        const float ax = start[3 * k], ay = start[3 * k + 1], az = start[3 * k + 2];
        const float ux = direction[3 * k], uy = direction[3 * k + 1], uz = direction[3 * k + 2];
        const float w = inverse[k];
        for (std::size_t c = 0; c < kGroup; ++c) {
          keepTwoSmallest(pointSegmentSquared(cx[c], cy[c], cz[c], ax, ay, az, ux, uy, uz, w),
                          nearest[c], second[c]);
        }
      }
    }
    // Lanes past `count` read the padding of the cell arrays and are not summed.
    float sum = 0.0F;
    for (std::size_t c = 0; c < count; ++c)
      sum += cellBound(nearest[c], second[c], cells.radius[begin + c], cells.count[begin + c]);
    bound += static_cast<double>(sum);
  }
  return bound;
}

SEGUE_ALWAYS_INLINE float boxFarSquared(float mx, float my, float mz, float loX, float loY,
                                        float loZ, float hiX, float hiY, float hiZ) {
  const float dx = std::max(mx - loX, hiX - mx);
  const float dy = std::max(my - loY, hiY - my);
  const float dz = std::max(mz - loZ, hiZ - mz);
  return dx * dx + dy * dy + dz * dz;
}

// Bounds of every block of the pool at once (loops over blocks innermost: contiguous). Per
// cell and block: the nearest box (each exemplar's element lies in it, so its distance is at
// least the box's near distance and at most its far one) and the second-nearest box; when the
// nearest box's far distance plus 2r is under the second's near distance, the cell has one
// nearest element in every exemplar of the block and Jensen's bound applies (see cellBound).
SEGUE_KERNEL_CLONES void blockBounds(const CellSummary& cells, const ExemplarPoolLayout& pool,
                                     std::vector<float>& bounds, std::vector<float>& nearest,
                                     std::vector<float>& second, std::vector<float>& nearestFar) {
  const auto blocks = static_cast<std::size_t>(pool.blockCount());
  bounds.assign(blocks, 0.0F);
  nearest.resize(blocks);
  second.resize(blocks);
  nearestFar.resize(blocks);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const float mx = cells.cx[c], my = cells.cy[c], mz = cells.cz[c];
    std::fill(nearest.begin(), nearest.end(), std::numeric_limits<float>::infinity());
    std::fill(second.begin(), second.end(), std::numeric_limits<float>::infinity());
    std::fill(nearestFar.begin(), nearestFar.end(), std::numeric_limits<float>::infinity());
    for (int k = 0; k < pool.elementCount(); ++k) {
      const std::size_t base = static_cast<std::size_t>(k) * blocks;
      const float* loX = pool.boxLoX.data() + base;
      const float* loY = pool.boxLoY.data() + base;
      const float* loZ = pool.boxLoZ.data() + base;
      const float* hiX = pool.boxHiX.data() + base;
      const float* hiY = pool.boxHiY.data() + base;
      const float* hiZ = pool.boxHiZ.data() + base;
      for (std::size_t b = 0; b < blocks; ++b) {
        const float near = boxSquared(mx, my, mz, loX[b], loY[b], loZ[b], hiX[b], hiY[b], hiZ[b]);
        const float far = boxFarSquared(mx, my, mz, loX[b], loY[b], loZ[b], hiX[b], hiY[b], hiZ[b]);
        nearestFar[b] = near < nearest[b] ? far : nearestFar[b];
        keepTwoSmallest(near, nearest[b], second[b]);
      }
    }
    const float n = cells.count[c];
    const float r = cells.radius[c];
    for (std::size_t b = 0; b < blocks; ++b) {
      const float d1 = std::sqrt(nearest[b]);
      const float straddles = static_cast<float>(std::sqrt(second[b]) - std::sqrt(nearestFar[b]) <
                                                 2.0F * r + kStraddleGuard);
      const float slack = straddles * r;
      bounds[b] += n * std::max(0.0F, d1 - slack);
    }
  }
}

// Bounds of the exemplars [first, first + count) of one block from the cells.
SEGUE_KERNEL_CLONES void exemplarBounds(const CellSummary& cells, const ExemplarPoolLayout& pool,
                                        std::int64_t first, int count, double* bounds) {
  constexpr int kBlock = ExemplarPoolLayout::kBlockSize;
  float nearest[kBlock];
  float second[kBlock];
  float sums[kBlock];
  std::fill(sums, sums + kBlock, 0.0F);
  const std::int64_t stride = pool.size();
  const bool joints = pool.measure() == FitMeasure::NearestJoint;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const float mx = cells.cx[c], my = cells.cy[c], mz = cells.cz[c];
    std::fill(nearest, nearest + kBlock, std::numeric_limits<float>::infinity());
    std::fill(second, second + kBlock, std::numeric_limits<float>::infinity());
    for (int k = 0; k < pool.elementCount(); ++k) {
      const auto base = static_cast<std::size_t>(k * stride + first);
      const float* ax = pool.ax.data() + base;
      const float* ay = pool.ay.data() + base;
      const float* az = pool.az.data() + base;
      if (joints) {
        for (int t = 0; t < count; ++t) {
          const float dx = mx - ax[t];
          const float dy = my - ay[t];
          const float dz = mz - az[t];
          keepTwoSmallest(dx * dx + dy * dy + dz * dz, nearest[t], second[t]);
        }
      } else {
        const float* ux = pool.ux.data() + base;
        const float* uy = pool.uy.data() + base;
        const float* uz = pool.uz.data() + base;
        const float* w = pool.w.data() + base;
        for (int t = 0; t < count; ++t) {
          keepTwoSmallest(
              pointSegmentSquared(mx, my, mz, ax[t], ay[t], az[t], ux[t], uy[t], uz[t], w[t]),
              nearest[t], second[t]);
        }
      }
    }
    const float n = cells.count[c];
    const float r = cells.radius[c];
    for (int t = 0; t < count; ++t)
      sums[t] += cellBound(nearest[t], second[t], r, n);
  }
  for (int t = 0; t < count; ++t)
    bounds[t] = static_cast<double>(sums[t]);
}

}  // namespace

ExemplarPoolLayout::ExemplarPoolLayout(std::vector<SkeletonGeometry> geometries, FitMeasure measure)
    : geometries_(std::move(geometries)), measure_(measure) {
  const auto count = static_cast<std::size_t>(size());
  if (count == 0) return;
  const bool joints = measure == FitMeasure::NearestJoint;
  elements_ = joints ? geometries_[0].jointCount() : geometries_[0].boneCount();
  const auto elements = static_cast<std::size_t>(elements_);
  for (auto* v : {&ax, &ay, &az, &ux, &uy, &uz, &w})
    v->assign(elements * count, 0.0F);
  for (std::size_t e = 0; e < count; ++e) {
    const SkeletonGeometry& g = geometries_[e];
    assert((joints ? g.jointCount() : g.boneCount()) == elements_);
    for (std::size_t k = 0; k < elements; ++k) {
      const std::size_t at = k * count + e;
      const float* a = joints ? g.jointXyz().data() + 3 * k : g.boneStart().data() + 3 * k;
      ax[at] = a[0];
      ay[at] = a[1];
      az[at] = a[2];
      if (!joints) {
        const float* u = g.boneDirection().data() + 3 * k;
        ux[at] = u[0];
        uy[at] = u[1];
        uz[at] = u[2];
        w[at] = g.boneInverseLengthSquared()[k];
      }
    }
  }
  blocks_ = (size() + kBlockSize - 1) / kBlockSize;
  const auto blocks = static_cast<std::size_t>(blocks_);
  for (auto* v : {&boxLoX, &boxLoY, &boxLoZ}) {
    v->assign(elements * blocks, std::numeric_limits<float>::infinity());
  }
  for (auto* v : {&boxHiX, &boxHiY, &boxHiZ}) {
    v->assign(elements * blocks, -std::numeric_limits<float>::infinity());
  }
  auto grow = [&](std::size_t at, float x, float y, float z) {
    boxLoX[at] = std::min(boxLoX[at], x);
    boxLoY[at] = std::min(boxLoY[at], y);
    boxLoZ[at] = std::min(boxLoZ[at], z);
    boxHiX[at] = std::max(boxHiX[at], x);
    boxHiY[at] = std::max(boxHiY[at], y);
    boxHiZ[at] = std::max(boxHiZ[at], z);
  };
  for (std::size_t e = 0; e < count; ++e) {
    const std::size_t block = e / kBlockSize;
    for (std::size_t k = 0; k < elements; ++k) {
      const std::size_t src = k * count + e;
      const std::size_t at = k * blocks + block;
      grow(at, ax[src], ay[src], az[src]);
      // A bone segment lies inside the box of its two end points.
      if (!joints) grow(at, ax[src] + ux[src], ay[src] + uy[src], az[src] + uz[src]);
    }
  }
}

void buildCellSummary(PointSetView points, double cellMetres, SearchScratch& scratch,
                      CellSummary& out) {
  const std::size_t n = points.size;
  std::size_t capacity = 64;
  while (capacity < 2 * n)
    capacity *= 2;
  if (scratch.slotKey.size() < capacity) {
    scratch.slotKey.resize(capacity);
    scratch.slotCell.resize(capacity);
  }
  std::fill(scratch.slotKey.begin(),
            scratch.slotKey.begin() + static_cast<std::ptrdiff_t>(capacity), kEmptySlot);
  scratch.pointCell.resize(n);
  scratch.sumX.clear();
  scratch.sumY.clear();
  scratch.sumZ.clear();
  out.count.clear();
  const double inverse = 1.0 / cellMetres;
  const std::uint64_t mask = capacity - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ix = static_cast<std::int64_t>(std::floor(points.x[i] * inverse));
    const auto iy = static_cast<std::int64_t>(std::floor(points.y[i] * inverse));
    const auto iz = static_cast<std::int64_t>(std::floor(points.z[i] * inverse));
    const std::uint64_t key = cellKey(ix, iy, iz);
    std::uint64_t slot = (key * 0x9E3779B97F4A7C15ULL) >> 40U & mask;
    while (scratch.slotKey[slot] != kEmptySlot && scratch.slotKey[slot] != key) {
      slot = (slot + 1) & mask;
    }
    if (scratch.slotKey[slot] == kEmptySlot) {
      scratch.slotKey[slot] = key;
      scratch.slotCell[slot] = static_cast<std::int32_t>(out.count.size());
      scratch.sumX.push_back(0.0);
      scratch.sumY.push_back(0.0);
      scratch.sumZ.push_back(0.0);
      out.count.push_back(0.0F);
    }
    const auto cell = static_cast<std::size_t>(scratch.slotCell[slot]);
    scratch.pointCell[i] = static_cast<std::int32_t>(cell);
    scratch.sumX[cell] += points.x[i];
    scratch.sumY[cell] += points.y[i];
    scratch.sumZ[cell] += points.z[i];
    out.count[cell] += 1.0F;
  }
  const std::size_t cells = out.count.size();
  out.cx.resize(cells);
  out.cy.resize(cells);
  out.cz.resize(cells);
  out.radius.assign(cells, 0.0F);
  for (std::size_t c = 0; c < cells; ++c) {
    const double count = out.count[c];
    out.cx[c] = static_cast<float>(scratch.sumX[c] / count);
    out.cy[c] = static_cast<float>(scratch.sumY[c] / count);
    out.cz[c] = static_cast<float>(scratch.sumZ[c] / count);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<std::size_t>(scratch.pointCell[i]);
    const float dx = points.x[i] - out.cx[c];
    const float dy = points.y[i] - out.cy[c];
    const float dz = points.z[i] - out.cz[c];
    out.radius[c] = std::max(out.radius[c], std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  // Padding so that kernels may read whole groups of cells past the last one.
  out.cells = cells;
  const std::size_t padded =
      (cells + CellSummary::kPadding - 1) / CellSummary::kPadding * CellSummary::kPadding;
  for (auto* v : {&out.cx, &out.cy, &out.cz, &out.radius, &out.count})
    v->resize(padded, 0.0F);
}

SearchOutcome searchBruteForce(PointSetView query, const ExemplarPoolLayout& pool) {
  SearchOutcome best;
  for (std::int64_t e = 0; e < pool.size(); ++e) {
    const double sum = fitDistanceSum(query, pool.geometry(e), pool.measure());
    if (sum < best.sum) best = {e, sum};
  }
  return best;
}

SearchOutcome searchPruned(PointSetView query, const ExemplarPoolLayout& pool,
                           const PrunedSearchOptions& options, std::int64_t hint,
                           SearchScratch& scratch, SearchCounters& counters) {
  SearchOutcome best;
  if (pool.size() == 0 || query.empty()) return best;
  const std::size_t points = query.size;

  auto score = [&](std::int64_t e) {
    ++counters.exactScores;
    const double sum = fitDistanceSum(query, pool.geometry(e), pool.measure(), best.sum);
    if (sum < best.sum || (sum == best.sum && e < best.exemplar)) {
      best = {e, sum};
    } else {
      ++counters.abandonedScores;
    }
  };
  if (hint >= 0 && hint < pool.size()) score(hint);

  buildCellSummary(query, options.coarseCellMetres, scratch, scratch.coarse);
  buildCellSummary(query, options.fineCellMetres, scratch, scratch.fine);

  // Blocks in increasing bound order: the first ones hold the likely winners, and once a
  // block's bound passes the best score every later block is out too.
  blockBounds(scratch.coarse, pool, scratch.blockBound, scratch.nearest, scratch.second,
              scratch.nearestFar);
  counters.coarseBounds += pool.blockCount();
  scratch.blockOrder.resize(static_cast<std::size_t>(pool.blockCount()));
  for (std::int64_t b = 0; b < pool.blockCount(); ++b) {
    scratch.blockOrder[static_cast<std::size_t>(b)] = {
        scratch.blockBound[static_cast<std::size_t>(b)], static_cast<std::int32_t>(b)};
  }
  std::sort(scratch.blockOrder.begin(), scratch.blockOrder.end());

  constexpr int kBlock = ExemplarPoolLayout::kBlockSize;
  double bounds[kBlock];
  for (const auto& [blockBound, block] : scratch.blockOrder) {
    if (deflate(blockBound, points) > best.sum) break;
    const std::int64_t first = static_cast<std::int64_t>(block) * kBlock;
    const int count = static_cast<int>(std::min<std::int64_t>(kBlock, pool.size() - first));
    exemplarBounds(scratch.coarse, pool, first, count, bounds);
    counters.coarseBounds += count;
    for (int t = 0; t < count; ++t) {
      const std::int64_t e = first + t;
      if (e == hint || deflate(bounds[t], points) > best.sum) continue;
      ++counters.fineBounds;
      if (deflate(fineBound(scratch.fine, pool.geometry(e), pool.measure()), points) > best.sum)
        continue;
      score(e);
    }
  }
  return best;
}

}  // namespace segue::detail
