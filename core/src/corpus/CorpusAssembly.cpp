#include "segue/corpus/CorpusAssembly.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace segue {

MotionGraphBuildOptions corpusGraphBuildOptions(const CorpusOptions& options,
                                                const CorpusGraphOptions& graph) {
  MotionGraphBuildOptions build;
  build.features = options.features;
  build.transitions = options.transitions;
  build.transitions.mode = graph.edges;
  build.selfLoops = options.selfLoops;
  build.loops = options.loops;
  build.loops.window = options.transitions.window;
  build.targetCoverage = graph.targetCoverage;
  return build;
}

Result<CorpusResult> assembleCorpus(const CorpusPlan& plan,
                                    std::span<const CorpusBlockResult> blocks,
                                    const CorpusGraphOptions& graph,
                                    const ProgressReporter& progress) {
  if (blocks.size() != plan.blocks().size()) {
    return Status(StatusCode::InvalidArgument, "a corpus needs all " +
                                                   std::to_string(plan.blocks().size()) +
                                                   " blocks, got " + std::to_string(blocks.size()));
  }
  CorpusResult result;
  const std::size_t clipCount = plan.clips().size();
  MotionGraphBuild parts;
  parts.loops.resize(clipCount);
  parts.loopStatus.resize(clipCount);
  const std::int64_t cells = plan.overviewCells();
  result.overviewCells = cells;
  result.overviewCellFrames = plan.overviewCellFrames();
  result.overview.assign(static_cast<std::size_t>(cells * cells),
                         std::numeric_limits<float>::quiet_NaN());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const CorpusBlockResult& block = blocks[b];
    if (block.block != static_cast<std::int64_t>(b)) {
      return Status(StatusCode::InvalidArgument, "corpus blocks out of order");
    }
    for (const CorpusPairResult& pair : block.pairs) {
      if (pair.a == pair.b) {
        const auto c = static_cast<std::size_t>(pair.a);
        parts.loops[c] = pair.loop;
        parts.loopStatus[c] = pair.loop ? Status::ok() : Status(pair.loopCode, pair.loopMessage);
        continue;
      }
      for (const TransitionCandidate& candidate : pair.candidates) {
        result.candidates.push_back({pair.a, candidate.row, pair.b, candidate.col, candidate.cost});
        result.candidates.push_back({pair.b, candidate.col, pair.a, candidate.row, candidate.cost});
      }
    }
    for (const CorpusOverviewCell& cell : block.cells) {
      const std::int64_t row = cell.index / cells;
      const std::int64_t col = cell.index % cells;
      float& upper = result.overview[static_cast<std::size_t>(row * cells + col)];
      if (!(upper <= cell.value)) upper = cell.value;
      result.overview[static_cast<std::size_t>(col * cells + row)] = upper;
    }
  }
  std::sort(result.candidates.begin(), result.candidates.end(),
            [](const TransitionEdge& x, const TransitionEdge& y) {
              return std::tie(x.sourceClip, x.targetClip, x.cost, x.sourceFrame, x.targetFrame) <
                     std::tie(y.sourceClip, y.targetClip, y.cost, y.sourceFrame, y.targetFrame);
            });
  std::vector<MotionGraphClip> clips;
  for (const CorpusClip& clip : plan.clips())
    clips.push_back({clip.name, clip.frames, clip.fps});
  auto build = assembleMotionGraph(std::move(clips), std::move(parts), result.candidates,
                                   corpusGraphBuildOptions(plan.options(), graph), progress);
  if (!build) return build.status();
  result.build = std::move(build).value();
  return result;
}

}  // namespace segue
