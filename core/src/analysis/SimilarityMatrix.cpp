#include "segue/analysis/SimilarityMatrix.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <string>

#include "DistMotionTileKernel.h"
#include "segue/util/MemoryBudget.h"

namespace segue {
namespace {

struct TileTask {
  std::int64_t rowBegin = 0;
  std::int64_t colBegin = 0;
  std::int64_t rowCount = 0;
  std::int64_t colCount = 0;
};

// Tiles of the rows x cols matrix; with `upperOnly` those on or above the diagonal; with
// maxLag >= 0 only those holding a pair with |p - q| <= maxLag.
std::vector<TileTask> planTiles(std::int64_t rows, std::int64_t cols, std::int64_t tile,
                                bool upperOnly, std::int64_t maxLag) {
  std::vector<TileTask> tasks;
  for (std::int64_t r = 0; r < rows; r += tile) {
    for (std::int64_t c = upperOnly ? r : 0; c < cols; c += tile) {
      const TileTask task{r, c, std::min(tile, rows - r), std::min(tile, cols - c)};
      if (maxLag >= 0) {
        // Smallest |p - q| inside the tile.
        const std::int64_t gap =
            std::max<std::int64_t>({0, task.colBegin - (task.rowBegin + task.rowCount - 1),
                                    task.rowBegin - (task.colBegin + task.colCount - 1)});
        if (gap > maxLag) continue;
      }
      tasks.push_back(task);
    }
  }
  return tasks;
}

// Runs `work(kernel, task)` for every task on all threads; one kernel (working memory) per
// thread. Stops early, returning Cancelled, when the token is set.
template <typename Work>
Status runTiles(const PoseFeatures& a, const std::vector<TileTask>& tasks, int window,
                std::int64_t tile, const ProgressReporter& progress, const char* what,
                Work&& work) {
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> stop{false};
  const auto total = static_cast<std::int64_t>(tasks.size());
#pragma omp parallel
  {
    detail::DistMotionTileKernel kernel(a.featureCount(), window, tile, tile);
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t t = 0; t < total; ++t) {
      if (stop.load(std::memory_order_relaxed) || progress.cancelled()) {
        stop.store(true, std::memory_order_relaxed);
        continue;
      }
      work(kernel, tasks[static_cast<std::size_t>(t)]);
      const std::int64_t finished = done.fetch_add(1) + 1;
      // The sink may not be thread-safe: only the first thread reports.
      if (omp_get_thread_num() == 0) {
        progress.report(static_cast<double>(finished) / static_cast<double>(total),
                        std::string(what) + ": tile " + std::to_string(finished) + " of " +
                            std::to_string(total));
      }
    }
  }
  if (stop.load() || progress.cancelled()) {
    return Status(StatusCode::Cancelled, std::string(what) + " stopped after " +
                                             std::to_string(done.load()) + " of " +
                                             std::to_string(total) + " tiles");
  }
  progress.report(1.0, std::string(what) + ": done");
  return Status::ok();
}

// Copies the transpose of the upper triangle into the lower one (self-similarity).
void mirrorUpperToLower(SimilarityMatrix& matrix, std::int64_t tile) {
  const std::int64_t n = matrix.rows();
  const std::int64_t blocks = (n + tile - 1) / tile;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t rb = 1; rb < blocks; ++rb) {
    for (std::int64_t cb = 0; cb < rb; ++cb) {
      // Lower tile (rb, cb) takes the transpose of upper tile (cb, rb), in cache-sized squares.
      constexpr std::int64_t kSquare = 64;
      const std::int64_t rowEnd = std::min(n, (rb + 1) * tile);
      const std::int64_t colEnd = std::min(n, (cb + 1) * tile);
      for (std::int64_t i0 = rb * tile; i0 < rowEnd; i0 += kSquare) {
        for (std::int64_t j0 = cb * tile; j0 < colEnd; j0 += kSquare) {
          for (std::int64_t i = i0; i < std::min(rowEnd, i0 + kSquare); ++i) {
            for (std::int64_t j = j0; j < std::min(colEnd, j0 + kSquare); ++j) {
              matrix.at(i, j) = matrix.at(j, i);
            }
          }
        }
      }
    }
  }
}

}  // namespace

Status SimilarityOptions::validate() const {
  if (window < 1 || window > 10000) {
    return Status(StatusCode::InvalidArgument,
                  "window N must be in 1 .. 10000, got " + std::to_string(window));
  }
  if (tileSize < 8 || tileSize > 16384) {
    return Status(StatusCode::InvalidArgument,
                  "tile size must be in 8 .. 16384, got " + std::to_string(tileSize));
  }
  return Status::ok();
}

SimilarityMatrix::SimilarityMatrix(std::int64_t rows, std::int64_t cols, int window)
    : rows_(rows),
      cols_(cols),
      window_(window),
      values_(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols),
              std::numeric_limits<float>::quiet_NaN()) {}

Result<SimilarityMatrix> computeSimilarityMatrix(const PoseFeatures& a, const PoseFeatures& b,
                                                 const SimilarityOptions& options,
                                                 const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  SEGUE_RETURN_IF_ERROR(validateDistMotionInputs(a, b, options.window));
  const double bytes = static_cast<double>(a.frameCount()) * static_cast<double>(b.frameCount()) *
                       static_cast<double>(sizeof(float));
  SEGUE_RETURN_IF_ERROR(
      checkMemoryFits(bytes,
                      "a " + std::to_string(a.frameCount()) + " x " +
                          std::to_string(b.frameCount()) + " DistMotion matrix",
                      "compute it in tiles or as an overview (segue similarity --overview K)",
                      options.maxMatrixBytes));
  // The same clip on both sides: the matrix is symmetric, so compute the upper half only.
  const bool self = &a == &b;
  const std::int64_t tile = options.tileSize;
  SimilarityMatrix matrix(a.frameCount(), b.frameCount(), options.window);
  const std::vector<std::uint8_t> rowDefined = definedWindowCentres(a, options.window);
  const std::vector<std::uint8_t> colDefined =
      self ? rowDefined : definedWindowCentres(b, options.window);
  const std::vector<TileTask> tasks = planTiles(matrix.rows(), matrix.cols(), tile, self, -1);
  float* values = matrix.values().data();
  const auto stride = static_cast<std::size_t>(matrix.cols());
  SEGUE_RETURN_IF_ERROR(runTiles(a, tasks, options.window, tile, progress, "similarity matrix",
                                 [&](detail::DistMotionTileKernel& kernel, const TileTask& task) {
                                   kernel.run(a, task.rowBegin, task.rowCount, rowDefined.data(), b,
                                              task.colBegin, task.colCount, colDefined.data(),
                                              values +
                                                  static_cast<std::size_t>(task.rowBegin) * stride +
                                                  static_cast<std::size_t>(task.colBegin),
                                              stride);
                                 }));
  if (self) mirrorUpperToLower(matrix, tile);
  return matrix;
}

Status visitSimilarityTiles(const PoseFeatures& a, const PoseFeatures& b,
                            const SimilarityOptions& options, bool selfSimilarity,
                            const SimilarityTileVisitor& visitor,
                            const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  SEGUE_RETURN_IF_ERROR(validateDistMotionInputs(a, b, options.window));
  if (selfSimilarity && a.frameCount() != b.frameCount()) {
    return Status(StatusCode::InvalidArgument,
                  "self-similarity asked for two clips of different lengths ('" + a.name() +
                      "' and '" + b.name() + "')");
  }
  const std::int64_t tile = options.tileSize;
  const std::vector<std::uint8_t> rowDefined = definedWindowCentres(a, options.window);
  const std::vector<std::uint8_t> colDefined =
      selfSimilarity ? rowDefined : definedWindowCentres(b, options.window);
  const std::vector<TileTask> tasks =
      planTiles(a.frameCount(), b.frameCount(), tile, selfSimilarity, options.maxLag);
  return runTiles(a, tasks, options.window, tile, progress, "similarity tiles",
                  [&](detail::DistMotionTileKernel& kernel, const TileTask& task) {
                    // One buffer per thread, kept from call to call: a visit may run inside
                    // another parallel loop (a corpus computes many small clip pairs at once, each
                    // on one thread), where every thread is thread 0 of its own team.
                    thread_local std::vector<float> buffer;
                    const auto cells = static_cast<std::size_t>(task.rowCount * task.colCount);
                    if (buffer.size() < cells) buffer.resize(cells);
                    kernel.run(a, task.rowBegin, task.rowCount, rowDefined.data(), b, task.colBegin,
                               task.colCount, colDefined.data(), buffer.data(),
                               static_cast<std::size_t>(task.colCount));
                    visitor(SimilarityTile{task.rowBegin, task.colBegin, task.rowCount,
                                           task.colCount, buffer.data()});
                  });
}

SimilarityMatrix computeSimilarityMatrixReference(const PoseFeatures& a, const PoseFeatures& b,
                                                  int window) {
  SimilarityMatrix matrix(a.frameCount(), b.frameCount(), window);
  for (std::int64_t p = 0; p < a.frameCount(); ++p) {
    for (std::int64_t q = 0; q < b.frameCount(); ++q)
      matrix.at(p, q) = distMotion(a, p, b, q, window);
  }
  return matrix;
}

}  // namespace segue
