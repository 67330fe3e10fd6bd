#include "segue/analysis/MotionGraphBuilder.h"

namespace segue {
namespace {

Status cancelled() {
  return Status(StatusCode::Cancelled, "motion graph cancelled");
}

}  // namespace

Status MotionGraphBuildOptions::validate() const {
  SEGUE_RETURN_IF_ERROR(transitions.validate());
  if (selfLoops) {
    SelfLoopOptions withWindow = loops;
    withWindow.window = transitions.window;
    SEGUE_RETURN_IF_ERROR(withWindow.validate());
  }
  return Status::ok();
}

Result<MotionGraphBuild> buildMotionGraph(std::span<const MotionGraphClipInput> clips,
                                          const MotionGraphBuildOptions& options,
                                          const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (clips.empty()) return Status(StatusCode::InvalidArgument, "no clips for a motion graph");
  progress.report(0.0, "extracting pose features");
  std::vector<PoseFeatures> features;
  std::vector<MotionGraphClip> graphClips;
  for (const MotionGraphClipInput& clip : clips) {
    if (clip.track == nullptr) {
      return Status(StatusCode::InvalidArgument, "clip '" + clip.name + "' has no skeleton track");
    }
    auto extracted = PoseFeatures::extract(*clip.track, options.features);
    if (!extracted) {
      return Status(extracted.status().code(),
                    "clip '" + clip.name + "': " + extracted.status().message());
    }
    features.push_back(std::move(extracted).value());
    graphClips.push_back({clip.name, clip.track->frameCount(), clip.fps});
  }

  MotionGraphBuild build;
  std::vector<GraphConnection> connections;
  SelfLoopOptions loopOptions = options.loops;
  loopOptions.window = options.transitions.window;
  const double loopShare = 0.5 / static_cast<double>(features.size());
  for (std::size_t c = 0; c < features.size(); ++c) {
    if (!options.selfLoops) {
      build.loops.emplace_back();
      build.loopStatus.push_back(Status(StatusCode::NotFound, "self-loops are off"));
      continue;
    }
    const double from = loopShare * static_cast<double>(c);
    auto loop = detectSelfLoop(features[c], graphClips[c].fps, loopOptions,
                               progress.stage(from, from + loopShare));
    if (progress.cancelled()) return cancelled();
    if (loop) {
      connections.push_back(
          selfLoopConnection(static_cast<int>(c), loop->to, loop->from, loop->cost));
      build.loops.emplace_back(*loop);
      build.loopStatus.push_back(Status::ok());
    } else if (loop.status().code() == StatusCode::NotFound ||
               loop.status().code() == StatusCode::InvalidArgument) {
      build.loops.emplace_back();
      build.loopStatus.push_back(loop.status());
    } else {
      return Status(loop.status().code(),
                    "self-loop of '" + clips[c].name + "': " + loop.status().message());
    }
  }
  if (features.size() > 1) {
    auto edges = findTransitionEdges(features, options.transitions, progress.stage(0.5, 0.95));
    if (progress.cancelled()) return cancelled();
    if (!edges) return edges.status();
    for (const TransitionEdge& edge : *edges)
      connections.push_back(transitionConnection(edge));
    build.transitionCount = static_cast<std::int64_t>(edges->size());
  }

  auto graph = MotionGraph::build(std::move(graphClips), connections);
  if (!graph) return graph.status();
  build.graph = std::move(graph).value();
  auto& parameters = build.graph.parameters();
  const TransitionOptions& t = options.transitions;
  parameters["window"] = std::int64_t{t.window};
  parameters["threshold"] = t.threshold;
  parameters["transition_mode"] = std::string(toString(t.mode));
  parameters["neighbourhood_radius"] = std::int64_t{t.neighbourhoodRadius};
  parameters["max_edges_per_pair"] = std::int64_t{t.maxEdgesPerPair};
  parameters["features"] = options.features.describe();
  parameters["self_loops"] = options.selfLoops;
  parameters["loop_rule"] = std::string(toString(loopOptions.rule));
  parameters["loop_threshold"] = loopOptions.threshold;
  parameters["min_loop_seconds"] = loopOptions.minLoopSeconds;
  parameters["pruned"] = false;
  progress.report(1.0, "motion graph done");
  return build;
}

}  // namespace segue
