#include "ExemplarSearch.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace segue::detail {
namespace {

// Float rounding of a bound and of an exact score each stay far below these (about 1e-6
// relative and a few micrometres per point); the margin costs no measurable pruning.
constexpr double kRelativeMargin = 1.0e-4;
constexpr double kPerPointMargin = 2.0e-5;

inline double deflate(double bound, std::size_t points) {
  return bound * (1.0 - kRelativeMargin) - static_cast<double>(points) * kPerPointMargin;
}

inline float pointSegmentSquared(float mx, float my, float mz, float ax, float ay, float az,
                                 float ux, float uy, float uz, float w) {
  const float px = mx - ax;
  const float py = my - ay;
  const float pz = mz - az;
  const float t = std::clamp((px * ux + py * uy + pz * uz) * w, 0.0F, 1.0F);
  const float dx = px - t * ux;
  const float dy = py - t * uy;
  const float dz = pz - t * uz;
  return dx * dx + dy * dy + dz * dz;
}

inline float boxSquared(float mx, float my, float mz, float loX, float loY, float loZ, float hiX,
                        float hiY, float hiZ) {
  const float dx = std::max(std::max(loX - mx, mx - hiX), 0.0F);
  const float dy = std::max(std::max(loY - my, my - hiY), 0.0F);
  const float dz = std::max(std::max(loZ - mz, mz - hiZ), 0.0F);
  return dx * dx + dy * dy + dz * dz;
}

inline std::uint64_t cellKey(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  constexpr std::int64_t kBias = 1 << 20;  // cells up to 2^20 edges from the origin
  return (static_cast<std::uint64_t>(ix + kBias) << 42U) |
         (static_cast<std::uint64_t>(iy + kBias) << 21U) | static_cast<std::uint64_t>(iz + kBias);
}

constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};

// Bound of exemplar e (element SoA) from the cells, for the elements of one exemplar.
double fineBound(const CellSummary& cells, const ExemplarPoolLayout& pool, std::int64_t e,
                 std::vector<float>& nearest) {
  const std::size_t count = cells.size();
  nearest.assign(count, std::numeric_limits<float>::infinity());
  const std::int64_t stride = pool.size();
  const bool joints = pool.measure() == FitMeasure::NearestJoint;
  for (int k = 0; k < pool.elementCount(); ++k) {
    const auto at = static_cast<std::size_t>(k * stride + e);
    const float ax = pool.ax[at], ay = pool.ay[at], az = pool.az[at];
    if (joints) {
      for (std::size_t c = 0; c < count; ++c) {
        const float dx = cells.cx[c] - ax;
        const float dy = cells.cy[c] - ay;
        const float dz = cells.cz[c] - az;
        nearest[c] = std::min(nearest[c], dx * dx + dy * dy + dz * dz);
      }
    } else {
      const float ux = pool.ux[at], uy = pool.uy[at], uz = pool.uz[at], w = pool.w[at];
      for (std::size_t c = 0; c < count; ++c) {
        nearest[c] = std::min(nearest[c], pointSegmentSquared(cells.cx[c], cells.cy[c], cells.cz[c],
                                                              ax, ay, az, ux, uy, uz, w));
      }
    }
  }
  double bound = 0.0;
  for (std::size_t c = 0; c < count; ++c) {
    bound += static_cast<double>(cells.count[c] *
                                 std::max(0.0F, std::sqrt(nearest[c]) - cells.radius[c]));
  }
  return bound;
}

// Bounds of every block of the pool at once (loops over blocks innermost: contiguous).
void blockBounds(const CellSummary& cells, const ExemplarPoolLayout& pool,
                 std::vector<float>& bounds, std::vector<float>& nearest) {
  const auto blocks = static_cast<std::size_t>(pool.blockCount());
  bounds.assign(blocks, 0.0F);
  nearest.resize(blocks);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const float mx = cells.cx[c], my = cells.cy[c], mz = cells.cz[c];
    std::fill(nearest.begin(), nearest.end(), std::numeric_limits<float>::infinity());
    for (int k = 0; k < pool.elementCount(); ++k) {
      const std::size_t base = static_cast<std::size_t>(k) * blocks;
      const float* loX = pool.boxLoX.data() + base;
      const float* loY = pool.boxLoY.data() + base;
      const float* loZ = pool.boxLoZ.data() + base;
      const float* hiX = pool.boxHiX.data() + base;
      const float* hiY = pool.boxHiY.data() + base;
      const float* hiZ = pool.boxHiZ.data() + base;
      for (std::size_t b = 0; b < blocks; ++b) {
        nearest[b] = std::min(
            nearest[b], boxSquared(mx, my, mz, loX[b], loY[b], loZ[b], hiX[b], hiY[b], hiZ[b]));
      }
    }
    const float n = cells.count[c];
    const float r = cells.radius[c];
    for (std::size_t b = 0; b < blocks; ++b) {
      bounds[b] += n * std::max(0.0F, std::sqrt(nearest[b]) - r);
    }
  }
}

// Bounds of the exemplars [first, first + count) of one block from the cells.
void exemplarBounds(const CellSummary& cells, const ExemplarPoolLayout& pool, std::int64_t first,
                    int count, double* bounds) {
  constexpr int kBlock = ExemplarPoolLayout::kBlockSize;
  float nearest[kBlock];
  float sums[kBlock];
  std::fill(sums, sums + kBlock, 0.0F);
  const std::int64_t stride = pool.size();
  const bool joints = pool.measure() == FitMeasure::NearestJoint;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const float mx = cells.cx[c], my = cells.cy[c], mz = cells.cz[c];
    std::fill(nearest, nearest + kBlock, std::numeric_limits<float>::infinity());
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
          nearest[t] = std::min(nearest[t], dx * dx + dy * dy + dz * dz);
        }
      } else {
        const float* ux = pool.ux.data() + base;
        const float* uy = pool.uy.data() + base;
        const float* uz = pool.uz.data() + base;
        const float* w = pool.w.data() + base;
        for (int t = 0; t < count; ++t) {
          nearest[t] = std::min(nearest[t], pointSegmentSquared(mx, my, mz, ax[t], ay[t], az[t],
                                                                ux[t], uy[t], uz[t], w[t]));
        }
      }
    }
    const float n = cells.count[c];
    const float r = cells.radius[c];
    for (int t = 0; t < count; ++t)
      sums[t] += n * std::max(0.0F, std::sqrt(nearest[t]) - r);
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
  blockBounds(scratch.coarse, pool, scratch.blockBound, scratch.nearest);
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
      if (deflate(fineBound(scratch.fine, pool, e, scratch.nearest), points) > best.sum) continue;
      score(e);
    }
  }
  return best;
}

}  // namespace segue::detail
