// What the motion graph adds on top of the DistMotion tiles: the transition search (best pair,
// all local minima) against a visit that only receives the tiles, the memory the search keeps,
// SCC pruning of a large graph, and stitching + smoothing a long walk.

#include <benchmark/benchmark.h>

#include <atomic>
#include <map>

#include "MotionTestClips.h"
#include "segue/analysis/GraphWalk.h"
#include "segue/analysis/TransitionEdges.h"

namespace segue {
namespace {

// Two takes of one motion with 2 mm jitter, `frames` each (30 fps).
struct Takes {
  PoseFeatures a;
  PoseFeatures b;
};

const Takes& takes(std::int64_t frames) {
  static std::map<std::int64_t, Takes> cache;
  auto found = cache.find(frames);
  if (found == cache.end()) {
    const test::ArticulatedMotion motion(3);
    const SkeletonTrack a = test::sampleMotion(motion, "a", frames, 0.0, 30.0, 0.002, 1);
    const SkeletonTrack b = test::sampleMotion(motion, "b", frames, 61.0, 30.0, 0.002, 2);
    found =
        cache.emplace(frames, Takes{*PoseFeatures::extract(a, {}), *PoseFeatures::extract(b, {})})
            .first;
  }
  return found->second;
}

void setPairRate(benchmark::State& state, std::int64_t frames) {
  state.counters["pairs/s"] =
      benchmark::Counter(static_cast<double>(frames) * static_cast<double>(frames),
                         benchmark::Counter::kIsIterationInvariantRate);
}

void BM_VisitTilesOnly(benchmark::State& state) {
  const std::int64_t frames = state.range(0);
  const Takes& t = takes(frames);
  for (auto _ : state) {
    std::atomic<std::int64_t> tiles{0};
    const Status s = visitSimilarityTiles(t.a, t.b, {.window = 5, .tileSize = 1024}, false,
                                          [&tiles](const SimilarityTile&) { ++tiles; });
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(tiles.load());
  }
  setPairRate(state, frames);
}

void runSearch(benchmark::State& state, TransitionMode mode) {
  const std::int64_t frames = state.range(0);
  const Takes& t = takes(frames);
  TransitionOptions options;
  options.mode = mode;
  std::size_t retained = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    TransitionCandidateSearch search(frames, frames, options);
    const Status s =
        visitSimilarityTiles(t.a, t.b, {.window = 5, .tileSize = options.tileSize}, false,
                             [&search](const SimilarityTile& tile) { search.consume(tile); });
    benchmark::DoNotOptimize(s);
    retained = search.retainedCells();
    found = search.finish().size();
  }
  setPairRate(state, frames);
  // How dense the work is: the share of the field below the threshold (counted outside timing).
  std::atomic<std::int64_t> below{0};
  (void)visitSimilarityTiles(t.a, t.b, {.window = 5, .tileSize = options.tileSize}, false,
                             [&below, &options](const SimilarityTile& tile) {
                               std::int64_t count = 0;
                               for (std::int64_t k = 0; k < tile.rowCount * tile.colCount; ++k) {
                                 count += tile.values[k] < options.threshold ? 1 : 0;
                               }
                               below += count;
                             });
  state.counters["below_threshold"] = static_cast<double>(below.load()) /
                                      (static_cast<double>(frames) * static_cast<double>(frames));
  state.counters["retained_cells"] = static_cast<double>(retained);
  state.counters["edges"] = static_cast<double>(found);
}

void BM_TransitionBestPair(benchmark::State& state) {
  runSearch(state, TransitionMode::BestPair);
}
void BM_TransitionAllMinima(benchmark::State& state) {
  runSearch(state, TransitionMode::AllLocalMinima);
}

// A graph of `clips` clips of 10,000 frames, each with `clips * 20` transitions to random other
// clips: hundreds of thousands of nodes and edges.
void BM_PruneLargestComponent(benchmark::State& state) {
  const int clips = static_cast<int>(state.range(0));
  test::SeededRandom random(9);
  std::vector<MotionGraphClip> graphClips;
  for (int c = 0; c < clips; ++c)
    graphClips.push_back({"clip" + std::to_string(c), 10000, 30.0});
  std::vector<GraphConnection> connections;
  for (int c = 0; c < clips; ++c) {
    for (int k = 0; k < clips * 20; ++k) {
      const int target = static_cast<int>(random.next() % static_cast<std::uint64_t>(clips));
      connections.push_back(
          transitionConnection({c, static_cast<std::int64_t>(random.next() % 9998), target,
                                static_cast<std::int64_t>(random.next() % 9998), 0.1F}));
    }
  }
  const MotionGraph graph = *MotionGraph::build(graphClips, connections);
  for (auto _ : state) {
    PruneReport report;
    benchmark::DoNotOptimize(graph.largestStronglyConnectedComponent(&report));
  }
  state.counters["nodes"] = graph.nodeCount();
  state.counters["edges"] = graph.edgeCount();
}

// A walk of 60 segments of 100 frames (200 s at 30 fps), smoothed with n = 3.
void BM_StitchAndSmoothWalk(benchmark::State& state) {
  const test::ArticulatedMotion motion(5);
  const SkeletonTrack track = test::sampleMotion(motion, "a", 6000);
  std::vector<GraphConnection> connections;
  GraphWalk walk;
  for (int s = 0; s < 60; ++s) {
    const std::int64_t first = 100 + (s * 797) % 5700;
    walk.segments.push_back({0, first, first + 99});
  }
  for (std::size_t s = 0; s + 1 < walk.segments.size(); ++s) {
    connections.push_back(transitionConnection(
        {0, walk.segments[s].lastFrame, 0, walk.segments[s + 1].firstFrame - 1, 0.2F}));
  }
  const MotionGraph graph = *MotionGraph::build({{"a", 6000, 30.0}}, connections);
  if (!resolveGraphWalk(walk, graph)) state.SkipWithError("walk does not follow the graph");
  const std::vector<const SkeletonTrack*> tracks = {&track};
  StitchOptions options;
  options.smoothing.replacedFrames = 3;
  for (auto _ : state)
    benchmark::DoNotOptimize(stitchGraphWalk(walk, graph, tracks, options));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(walk.frameCount()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_VisitTilesOnly)->Arg(8000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransitionBestPair)->Arg(8000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransitionAllMinima)->Arg(8000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PruneLargestComponent)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StitchAndSmoothWalk)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace segue

BENCHMARK_MAIN();
