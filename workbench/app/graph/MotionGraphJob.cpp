#include "graph/MotionGraphJob.h"

#include <algorithm>
#include <string>

#include "segue/analysis/MotionGraphBuilder.h"
#include "similarity/SimilarityJob.h"

namespace segue::app {

namespace {

MotionGraphResult failed(Status status) {
  MotionGraphResult result;
  result.status = std::move(status);
  return result;
}

Status cancelled() {
  return Status(StatusCode::Cancelled, "motion graph cancelled");
}

}  // namespace

MotionGraphResult computeMotionGraph(const std::vector<std::shared_ptr<const Capture>>& captures,
                                     const MotionGraphRequest& request,
                                     const ProgressReporter& progress) {
  if (captures.empty()) return failed(Status(StatusCode::InvalidArgument, "no captures"));
  MotionGraphResult result;
  std::vector<MotionGraphClipInput> clips;
  for (std::size_t c = 0; c < captures.size(); ++c) {
    const Capture& capture = *captures[c];
    std::shared_ptr<const SkeletonTrack> track =
        c < request.tracks.size() ? request.tracks[c] : nullptr;
    if (!track) {
      const SkeletonTrack* own = similarityTrack(capture, request.role);
      if (own == nullptr) {
        return failed(Status(StatusCode::InvalidArgument, "capture has no skeleton track",
                             {.file = capture.name()}));
      }
      track = std::shared_ptr<const SkeletonTrack>(captures[c], own);
    }
    if (c == 0) result.roleUsed = track->role();
    clips.push_back({.name = capture.name(), .track = track.get(), .fps = capture.fps()});
    result.tracks.push_back(std::move(track));
  }

  MotionGraphBuildOptions options;
  options.features = request.features;
  options.transitions.window = request.window;
  options.transitions.threshold = request.transitionThreshold;
  options.transitions.mode = request.mode;
  if (request.mode == TransitionMode::AllLocalMinima || request.targetCoverage > 0.0) {
    options.transitions.neighbourhoodRadius = request.neighbourhoodRadius;
    options.transitions.maxEdgesPerPair = request.maxEdgesPerPair;
  }
  options.targetCoverage = request.targetCoverage;
  options.loops.threshold = request.selfLoopThreshold;
  options.loops.minLoopSeconds = request.minLoopSeconds;
  options.loops.rule = request.selfLoopRule;
  options.loops.maxPeriodSeconds = request.maxPeriodSeconds;
  Result<MotionGraphBuild> built = buildMotionGraph(clips, options, progress);
  if (progress.cancelled()) return failed(cancelled());
  if (!built) return failed(built.status());
  result.graph = std::move(built->graph);
  result.selfLoopStatus = std::move(built->loopStatus);
  result.coverageReached = built->coverageReached;
  result.graph.parameters()["track"] = std::string(toString(result.roleUsed));

  // Which nodes pruning keeps: the view greys out the others rather than hiding them.
  const MotionGraph kept = result.graph.largestStronglyConnectedComponent(&result.pruning);
  result.inLargestComponent.assign(result.graph.nodes().size(), false);
  for (std::size_t n = 0; n < result.graph.nodes().size(); ++n) {
    const GraphNode& node = result.graph.nodes()[n];
    result.inLargestComponent[n] =
        std::find(kept.nodes().begin(), kept.nodes().end(), node) != kept.nodes().end();
  }
  result.connectivity = connectivityOf(result.graph, kept);
  progress.report(1.0, "motion graph done");
  return result;
}

}  // namespace segue::app
