#pragma once
// The motion-graph paper §3.2 from skeleton tracks to a motion graph, in one call: pose features of
// every clip, a self-loop per clip, the transition edges between every ordered pair of clips, and
// the MotionGraph they cut the clips into (with the parameters recorded in it). The command
// line, the report and the workbench all build their graphs here.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "segue/analysis/MotionGraph.h"
#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/TransitionEdges.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

struct MotionGraphClipInput {
  std::string name;  // unique within the graph; used in messages and exports
  const SkeletonTrack* track = nullptr;
  double fps = 30.0;
};

struct MotionGraphBuildOptions {
  FeatureSpec features;
  TransitionOptions transitions;  // its window is the window of the self-loops too
  bool selfLoops = true;
  SelfLoopOptions loops;  // window taken from `transitions`
  // Above 0 (coverage mode): the paper's best pair of every clip pair, then the cheapest further
  // local minima of the DistMotion fields (below the threshold, at most maxEdgesPerPair per pair
  // when set) until the largest strongly connected component holds this share of the frames,
  // or every candidate is in. 0: transitions.mode alone decides (the paper's rule by default).
  double targetCoverage = parameter_defaults::kGraphCoverage;
  Status validate() const;
};

struct MotionGraphBuild {
  MotionGraph graph;                           // unpruned
  std::vector<std::optional<SelfLoop>> loops;  // by clip; empty when the clip has none
  std::vector<Status> loopStatus;              // by clip: Ok, or why it has no self-loop
  std::int64_t transitionCount = 0;
  // Coverage mode: the paper's best pairs, the further minima added, and whether the target
  // was reached (false: every candidate below the threshold was not enough).
  std::int64_t bestPairTransitions = 0;
  std::int64_t addedTransitions = 0;
  bool coverageReached = true;
};

// A clip without a self-loop (none below the threshold, or too short for one) stays a clip of
// the graph, its reason in loopStatus. Cancellation through `progress` returns Cancelled.
Result<MotionGraphBuild> buildMotionGraph(std::span<const MotionGraphClipInput> clips,
                                          const MotionGraphBuildOptions& options,
                                          const ProgressReporter& progress = {});

// What buildMotionGraph does once its searches are done, for callers that search themselves (a
// corpus, block by block): the graph of `clips` from `parts` (loops and loopStatus by clip; the
// rest is filled in) and `edges`, sorted as findTransitionEdges sorts them. Edges may hold every
// local minimum of each clip pair: coverage mode chooses among them, the paper's rule keeps the
// cheapest of each pair, AllLocalMinima keeps them all.
Result<MotionGraphBuild> assembleMotionGraph(std::vector<MotionGraphClip> clips,
                                             MotionGraphBuild parts,
                                             std::span<const TransitionEdge> edges,
                                             const MotionGraphBuildOptions& options,
                                             const ProgressReporter& progress = {});

}  // namespace segue
