// Exemplar re-estimation on a synthetic capture (ReestimationScene.h): the pruned search on
// the whole capture, and the brute-force reference on a shorter one, from which its cost per
// (failing frame, exemplar) pair is taken and scaled to the full capture's pair count.
// Person clouds are built in memory: segmentation (bench_segmentation) is not included.

#include <benchmark/benchmark.h>

#include <ctime>
#include <map>

#include "ReestimationScene.h"
#include "segue/analysis/ExemplarReestimator.h"

namespace {

using namespace segue;

const test::Scene& scene(std::int64_t frames) {
  static std::map<std::int64_t, test::Scene> scenes;
  auto it = scenes.find(frames);
  if (it == scenes.end()) {
    it =
        scenes
            .emplace(frames, test::makeScene({.frames = frames, .pointsPerFrame = 1500, .seed = 5}))
            .first;
  }
  return it->second;
}

constexpr double kThreshold = 0.12;  // the scene's true skeletons fit at 0.10-0.11 m

void run(benchmark::State& state, ExemplarSearch search) {
  const test::Scene& s = scene(state.range(0));
  const auto views = s.views();
  const ReestimationInput input{"bench", &s.sensor, views, &s.truth};
  ReestimationResult last;
  double cpuSeconds = 0.0;
  for (auto _ : state) {
    // Process CPU time over all threads: on a loaded machine wall time says little.
    const std::clock_t cpuStart = std::clock();
    ExemplarReestimatorOptions options{.thresholdMetres = kThreshold, .search = search};
    auto result = ExemplarReestimator(options).run(std::span(&input, 1));
    if (!result) {
      state.SkipWithError(result.status().describe().c_str());
      return;
    }
    last = std::move(result).value();
    cpuSeconds += static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;
  }
  const auto& summary = last.captures[0].summary;
  state.counters["frames"] = static_cast<double>(summary.frames);
  state.counters["failing"] = static_cast<double>(last.search.queries);
  state.counters["pairs"] = static_cast<double>(last.search.poolPairs);
  state.counters["coarse_bounds"] = static_cast<double>(last.search.coarseBounds);
  state.counters["fine_bounds"] = static_cast<double>(last.search.fineBounds);
  state.counters["exact_scores"] = static_cast<double>(last.search.exactScores);
  state.counters["search_s"] = last.search.searchSeconds;
  state.counters["cpu_s"] = cpuSeconds / static_cast<double>(state.iterations());
  state.counters["cpu_s_per_pair"] =
      state.counters["cpu_s"] /
      static_cast<double>(std::max<std::int64_t>(1, last.search.poolPairs));
  state.counters["s_per_pair"] =
      last.search.searchSeconds /
      static_cast<double>(std::max<std::int64_t>(1, last.search.poolPairs));
  state.counters["valid_before"] = summary.fractionValidBefore();
  state.counters["valid_after"] = summary.fractionValidAfter();
}

void BM_ReestimatePruned(benchmark::State& state) {
  run(state, ExemplarSearch::Pruned);
}
void BM_ReestimateBruteForce(benchmark::State& state) {
  run(state, ExemplarSearch::BruteForce);
}

BENCHMARK(BM_ReestimatePruned)
    ->Arg(1800)
    ->Arg(18000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(BM_ReestimateBruteForce)
    ->Arg(1800)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
