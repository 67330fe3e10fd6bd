// Exemplar re-estimation on a synthetic capture (ReestimationScene.h): the pruned search on
// the whole capture, and the brute-force reference on a shorter one, from which its cost per
// (failing frame, exemplar) pair is taken and scaled to the full capture's pair count.
// Person clouds are built in memory: segmentation (bench_segmentation) is not included.

#include <benchmark/benchmark.h>

#include <ctime>
#include <limits>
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

// How close the pool's fits are to one another: for every failing frame, the share of the
// exemplars whose exact fit (mean distance per point) lies within 1, 2 and 5 mm of the best.
// A search that must return exactly the brute force's exemplar has to score exactly every
// exemplar its bounds cannot separate from the best, so these shares are the exact work left
// to any bound whose slack is 1, 2 or 5 mm per point.
void BM_NearTies(benchmark::State& state) {
  const test::Scene& s = scene(state.range(0));
  const auto views = s.views();
  const ReestimationInput input{"bench", &s.sensor, views, &s.truth};
  auto result = ExemplarReestimator({.thresholdMetres = kThreshold}).run(std::span(&input, 1));
  if (!result) {
    state.SkipWithError(result.status().describe().c_str());
    return;
  }
  const auto& frames = result->captures[0].frames;
  const JointSet& joints = s.sensor.jointSet();
  std::vector<SkeletonGeometry> pool;
  std::vector<std::int64_t> queries;
  for (std::int64_t f = 0; f < s.sensor.frameCount(); ++f) {
    const FrameStatus status = frames[static_cast<std::size_t>(f)].status;
    if (status == FrameStatus::Valid || status == FrameStatus::Exemplar) {
      bool complete = true;
      for (const TrackingState joint : s.sensor.states(f))
        complete = complete && joint != TrackingState::NotTracked;
      if (complete) pool.push_back(SkeletonGeometry::fromPositions(joints, s.sensor.positions(f)));
    } else if (!views[static_cast<std::size_t>(f)].empty()) {
      queries.push_back(f);
    }
  }
  const double margins[3] = {0.001, 0.002, 0.005};
  std::int64_t within[3] = {0, 0, 0};
  std::int64_t pairs = 0;
  std::vector<double> scores(pool.size());
  for (auto _ : state) {
    within[0] = within[1] = within[2] = pairs = 0;
    for (const std::int64_t f : queries) {
      const PointSetView cloud = views[static_cast<std::size_t>(f)];
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t e = 0; e < pool.size(); ++e) {
        scores[e] = fitDistanceSum(cloud, pool[e], FitMeasure::NearestJoint) /
                    static_cast<double>(cloud.size);
        best = std::min(best, scores[e]);
      }
      for (const double score : scores) {
        for (int m = 0; m < 3; ++m)
          within[m] += score - best <= margins[m] ? 1 : 0;
      }
      pairs += static_cast<std::int64_t>(pool.size());
    }
  }
  state.counters["pool"] = static_cast<double>(pool.size());
  state.counters["failing"] = static_cast<double>(queries.size());
  state.counters["within_1mm"] = static_cast<double>(within[0]) / static_cast<double>(pairs);
  state.counters["within_2mm"] = static_cast<double>(within[1]) / static_cast<double>(pairs);
  state.counters["within_5mm"] = static_cast<double>(within[2]) / static_cast<double>(pairs);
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
BENCHMARK(BM_NearTies)->Arg(1800)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
