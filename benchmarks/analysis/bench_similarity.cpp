// DistPose + DistMotion throughput on seeded random-walk clips (5 feature points, N = 5).
// A "frame pair" is one DistMotion output. Wall time is the measure; CPU time is that of the
// whole process (all threads), which stays meaningful when the machine is shared. Run with
// --benchmark_filter=... as usual, or
//   bench_similarity --dump=<folder> --frames=2000,10000
// to write the clips' features (frames x 15 float32, feature-major columns: k * 3 + axis) and,
// for clips up to 4000 frames, the full DistMotion matrix, for tools/bench/compare_similarity.py.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "RandomWalkTrack.h"
#include "segue/analysis/SimilarityOverview.h"
#include "segue/util/NpyWriter.h"

namespace segue {
namespace {

constexpr std::uint64_t kSeedA = 1;
constexpr std::uint64_t kSeedB = 2;

// Clips are generated once per size and kept for all benchmarks.
const PoseFeatures& clip(std::int64_t frames, std::uint64_t seed) {
  static std::map<std::pair<std::int64_t, std::uint64_t>, std::unique_ptr<PoseFeatures>> cache;
  auto& slot = cache[{frames, seed}];
  if (!slot) {
    Result<PoseFeatures> extracted =
        PoseFeatures::extract(test::randomWalkTrack(frames, seed), FeatureSpec{});
    if (!extracted) {
      std::cerr << extracted.status().describe() << "\n";
      std::abort();
    }
    slot = std::make_unique<PoseFeatures>(std::move(extracted).value());
  }
  return *slot;
}

void reportPairs(benchmark::State& state, double pairsPerIteration) {
  state.counters["pairs"] = pairsPerIteration;
  state.counters["pairs_per_s"] = benchmark::Counter(
      pairsPerIteration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The whole N x M matrix in memory (two different clips: no symmetry to exploit).
void BM_FullMatrixCross(benchmark::State& state) {
  const PoseFeatures& a = clip(state.range(0), kSeedA);
  const PoseFeatures& b = clip(state.range(0), kSeedB);
  for (auto _ : state) {
    Result<SimilarityMatrix> matrix = computeSimilarityMatrix(a, b, SimilarityOptions{});
    if (!matrix) state.SkipWithError(matrix.status().describe().c_str());
    benchmark::DoNotOptimize(matrix->values().data());
  }
  reportPairs(state, static_cast<double>(a.frameCount()) * static_cast<double>(b.frameCount()));
}

// Tiles streamed to a min-pooled 1000 x 1000 overview: memory stays at threads x tile^2.
void BM_TiledOverviewCross(benchmark::State& state) {
  const PoseFeatures& a = clip(state.range(0), kSeedA);
  const PoseFeatures& b = clip(state.range(0), kSeedB);
  for (auto _ : state) {
    Result<SimilarityOverview> overview =
        computeSimilarityOverview(a, b, SimilarityOptions{}, 1000);
    if (!overview) state.SkipWithError(overview.status().describe().c_str());
    benchmark::DoNotOptimize(overview->values().data());
  }
  reportPairs(state, static_cast<double>(a.frameCount()) * static_cast<double>(b.frameCount()));
}

// Self-similarity of one clip: tiles on and above the diagonal only. "pairs" counts the
// outputs computed (about half the matrix); "matrix_pairs_per_s" the full N x N it stands for.
void BM_TiledOverviewSelf(benchmark::State& state) {
  const PoseFeatures& a = clip(state.range(0), kSeedA);
  const std::int64_t tile = SimilarityOptions{}.tileSize;
  const std::int64_t blocks = (a.frameCount() + tile - 1) / tile;
  double computed = 0.0;  // outputs in the upper tiles, ragged edges included
  for (std::int64_t r = 0; r < blocks; ++r) {
    for (std::int64_t c = r; c < blocks; ++c) {
      computed += static_cast<double>(std::min(tile, a.frameCount() - r * tile)) *
                  static_cast<double>(std::min(tile, a.frameCount() - c * tile));
    }
  }
  for (auto _ : state) {
    Result<SimilarityOverview> overview =
        computeSimilarityOverview(a, a, SimilarityOptions{}, 1000);
    if (!overview) state.SkipWithError(overview.status().describe().c_str());
    benchmark::DoNotOptimize(overview->values().data());
  }
  reportPairs(state, computed);
  const double full = static_cast<double>(a.frameCount()) * static_cast<double>(a.frameCount());
  state.counters["matrix_pairs_per_s"] = benchmark::Counter(
      full * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_FullMatrixCross)
    ->Arg(2000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK(BM_TiledOverviewCross)
    ->Arg(2000)
    ->Arg(10000)
    ->Arg(30000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK(BM_TiledOverviewSelf)
    ->Arg(30000)
    ->Arg(108000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);

// Features as a frames x 15 matrix, column k * 3 + axis.
Status writeFeatures(const PoseFeatures& features, const std::filesystem::path& file) {
  const std::int64_t frames = features.frameCount();
  const int columns = 3 * features.featureCount();
  std::vector<float> values(static_cast<std::size_t>(frames * columns));
  for (std::int64_t f = 0; f < frames; ++f) {
    for (int c = 0; c < columns; ++c) {
      values[static_cast<std::size_t>(f * columns + c)] = features.coordinate(c / 3, c % 3)[f];
    }
  }
  return writeNpyFloat32(file, values, frames, columns);
}

int dump(const std::filesystem::path& folder, const std::string& sizes) {
  std::filesystem::create_directories(folder);
  std::size_t start = 0;
  while (start < sizes.size()) {
    const std::size_t end = std::min(sizes.find(',', start), sizes.size());
    const std::int64_t frames = std::stoll(sizes.substr(start, end - start));
    start = end + 1;
    const std::string tag = std::to_string(frames);
    const PoseFeatures& a = clip(frames, kSeedA);
    const PoseFeatures& b = clip(frames, kSeedB);
    Status status = writeFeatures(a, folder / ("a_" + tag + ".npy"));
    if (status.isOk()) status = writeFeatures(b, folder / ("b_" + tag + ".npy"));
    if (status.isOk() && frames <= 4000) {
      Result<SimilarityMatrix> matrix = computeSimilarityMatrix(a, b, SimilarityOptions{});
      status = matrix ? writeNpyFloat32(folder / ("distmotion_" + tag + ".npy"), matrix->values(),
                                        matrix->rows(), matrix->cols())
                      : matrix.status();
    }
    if (!status.isOk()) {
      std::cerr << status.describe() << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace
}  // namespace segue

int main(int argc, char** argv) {
  std::string dumpFolder;
  std::string sizes = "2000,10000,30000";
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument.rfind("--dump=", 0) == 0) dumpFolder = argument.substr(7);
    if (argument.rfind("--frames=", 0) == 0) sizes = argument.substr(9);
  }
  if (!dumpFolder.empty()) return segue::dump(dumpFolder, sizes);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
