#pragma once
// A corpus put together from its blocks: the motion graph (the same one buildMotionGraph makes
// of the same clips), every transition candidate, and the min-pooled overview of the whole
// all-pairs DistMotion field.

#include <cstdint>
#include <span>
#include <vector>

#include "segue/analysis/MotionGraphBuilder.h"
#include "segue/corpus/CorpusBlock.h"
#include "segue/corpus/CorpusPlan.h"

namespace segue {

struct CorpusGraphOptions {
  // BestPair: the paper's edge per clip pair; AllLocalMinima: every candidate kept.
  TransitionMode edges = TransitionMode::BestPair;
  double targetCoverage = 0.0;  // above 0: coverage mode (MotionGraphBuildOptions)
};

struct CorpusResult {
  MotionGraphBuild build;                  // unpruned
  std::vector<TransitionEdge> candidates;  // both directions, sorted as findTransitionEdges
  std::int64_t overviewCells = 0;
  std::int64_t overviewCellFrames = 1;
  std::vector<float> overview;  // cells x cells, symmetric; NaN where no pair is defined
};

// `blocks` must be every block of the plan, by index.
Result<CorpusResult> assembleCorpus(const CorpusPlan& plan,
                                    std::span<const CorpusBlockResult> blocks,
                                    const CorpusGraphOptions& graph,
                                    const ProgressReporter& progress = {});

// The MotionGraphBuildOptions the corpus graph is built with (and buildMotionGraph would need
// to give the same graph).
MotionGraphBuildOptions corpusGraphBuildOptions(const CorpusOptions& options,
                                                const CorpusGraphOptions& graph);

}  // namespace segue
