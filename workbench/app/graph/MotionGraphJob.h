#pragma once
// The motion graph of a session as the motion-graph view shows it: a self-loop per clip and the
// transition edges between every ordered pair of clips (the motion-graph paper section 3.2), built
// into a MotionGraph by buildMotionGraph (MotionGraphBuilder.h), as `segue graph` builds it. The
// whole graph is kept, with the nodes of its largest strongly connected component marked, so the
// view can show what pruning would drop. Plain data, computed on a worker.

#include <cstdint>
#include <memory>
#include <vector>

#include "segue/analysis/MotionGraph.h"
#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/TransitionEdges.h"
#include "segue/capture/Capture.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue::app {

struct MotionGraphRequest {
  TrackRole role = TrackRole::Sensor;  // the track of each capture (the sensor's when absent)
  int window = parameter_defaults::kSimilarityWindow;
  FeatureSpec features;  // DistPose's feature points
  double transitionThreshold = kDefaultTransitionThreshold;
  TransitionMode mode = TransitionMode::BestPair;
  int neighbourhoodRadius = 5;  // AllLocalMinima only
  int maxEdgesPerPair = 8;      // AllLocalMinima only: keeps the view readable
  SelfLoopRule selfLoopRule = SelfLoopRule::Repetition;
  double selfLoopThreshold = parameter_defaults::kSelfLoopThreshold;
  double minLoopSeconds = parameter_defaults::kSelfLoopMinSeconds;
  double maxPeriodSeconds = parameter_defaults::kSelfLoopMaxPeriodSeconds;  // repetition rule
  // Above 0: coverage mode (MotionGraphBuildOptions::targetCoverage), searching like
  // AllLocalMinima with its radius and per-pair cap.
  double targetCoverage = 0.0;
  // Tracks computed outside the captures (re-estimated ones), by capture; null entries (or a
  // short vector) fall back to the role's track.
  std::vector<std::shared_ptr<const SkeletonTrack>> tracks;
};

struct MotionGraphResult {
  Status status;  // not Ok: nothing else is set
  MotionGraph graph;
  std::vector<bool> inLargestComponent;  // by node: kept when the graph is pruned
  PruneReport pruning;
  GraphConnectivity connectivity;      // of the whole graph: what its largest component covers
  bool coverageReached = true;         // coverage mode: false when every candidate was not enough
  std::vector<Status> selfLoopStatus;  // by clip: Ok, or why it has no self-loop
  // The track each clip was built from (for posing the graph player), sharing the capture's
  // lifetime where it is the capture's own.
  std::vector<std::shared_ptr<const SkeletonTrack>> tracks;
  TrackRole roleUsed = TrackRole::Sensor;
};

// Clip k of the graph is capture k of `captures`.
MotionGraphResult computeMotionGraph(const std::vector<std::shared_ptr<const Capture>>& captures,
                                     const MotionGraphRequest& request,
                                     const ProgressReporter& progress = {});

}  // namespace segue::app
