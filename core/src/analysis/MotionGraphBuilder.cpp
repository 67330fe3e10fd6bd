#include "segue/analysis/MotionGraphBuilder.h"

#include <algorithm>

namespace segue {
namespace {

Status cancelled() {
  return Status(StatusCode::Cancelled, "motion graph cancelled");
}

bool sameClipPair(const TransitionEdge& a, const TransitionEdge& b) {
  return a.sourceClip == b.sourceClip && a.targetClip == b.targetClip;
}

// Coverage mode: `edges` are every clip pair's local minima, sorted by clip pair then cost. The
// first of each pair is the paper's best pair; of the rest, the cheapest k are added, with the
// smallest k whose largest strongly connected component reaches the target. Adding a connection
// only cuts nodes and adds paths, so coverage never falls as k grows: a binary search over k
// builds about log2(candidates) graphs.
Result<std::vector<TransitionEdge>> chooseForCoverage(const std::vector<MotionGraphClip>& clips,
                                                      const std::vector<GraphConnection>& loops,
                                                      std::span<const TransitionEdge> edges,
                                                      double target, MotionGraphBuild& build,
                                                      const ProgressReporter& progress) {
  std::vector<TransitionEdge> chosen;
  std::vector<TransitionEdge> extras;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    (i == 0 || !sameClipPair(edges[i], edges[i - 1]) ? chosen : extras).push_back(edges[i]);
  }
  std::stable_sort(
      extras.begin(), extras.end(),
      [](const TransitionEdge& a, const TransitionEdge& b) { return a.cost < b.cost; });
  auto coverage = [&](std::size_t k) -> Result<double> {
    std::vector<GraphConnection> connections = loops;
    for (const TransitionEdge& edge : chosen)
      connections.push_back(transitionConnection(edge));
    for (std::size_t i = 0; i < k; ++i)
      connections.push_back(transitionConnection(extras[i]));
    auto graph = MotionGraph::build(clips, connections);
    if (!graph) return graph.status();
    return connectivityOf(*graph).frameShare();
  };
  std::size_t low = 0;
  std::size_t high = extras.size();
  auto all = coverage(high);
  if (!all) return all.status();
  build.coverageReached = *all >= target;
  if (build.coverageReached) {
    while (low < high) {  // smallest k with coverage(k) >= target
      if (progress.cancelled()) return cancelled();
      const std::size_t middle = low + (high - low) / 2;
      auto share = coverage(middle);
      if (!share) return share.status();
      if (*share >= target) {
        high = middle;
      } else {
        low = middle + 1;
      }
    }
  }
  build.bestPairTransitions = static_cast<std::int64_t>(chosen.size());
  build.addedTransitions = static_cast<std::int64_t>(high);
  chosen.insert(chosen.end(), extras.begin(), extras.begin() + static_cast<std::ptrdiff_t>(high));
  return chosen;
}

}  // namespace

Status MotionGraphBuildOptions::validate() const {
  SEGUE_RETURN_IF_ERROR(transitions.validate());
  if (!(targetCoverage >= 0.0 && targetCoverage <= 1.0)) {
    return Status(StatusCode::InvalidArgument, "target coverage must be in 0 .. 1");
  }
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
  std::vector<TransitionEdge> edges;
  if (features.size() > 1) {
    TransitionOptions search = options.transitions;
    if (options.targetCoverage > 0.0) search.mode = TransitionMode::AllLocalMinima;
    auto found = findTransitionEdges(features, search, progress.stage(0.5, 0.9));
    if (progress.cancelled()) return cancelled();
    if (!found) return found.status();
    edges = std::move(found).value();
  }
  return assembleMotionGraph(std::move(graphClips), std::move(build), edges, options,
                             progress.stage(0.9, 1.0));
}

Result<MotionGraphBuild> assembleMotionGraph(std::vector<MotionGraphClip> clips,
                                             MotionGraphBuild parts,
                                             std::span<const TransitionEdge> edges,
                                             const MotionGraphBuildOptions& options,
                                             const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (parts.loops.size() != clips.size() || parts.loopStatus.size() != clips.size()) {
    return Status(StatusCode::InvalidArgument, "a self-loop entry is needed for every clip");
  }
  MotionGraphBuild build = std::move(parts);
  std::vector<GraphConnection> connections;
  for (std::size_t c = 0; c < build.loops.size(); ++c) {
    if (!build.loops[c]) continue;
    const SelfLoop& loop = *build.loops[c];
    connections.push_back(selfLoopConnection(static_cast<int>(c), loop.to, loop.from, loop.cost));
  }
  std::vector<TransitionEdge> chosen;
  if (options.targetCoverage > 0.0) {
    progress.report(0.0, "adding transitions for coverage");
    auto covered =
        chooseForCoverage(clips, connections, edges, options.targetCoverage, build, progress);
    if (!covered) return covered.status();
    chosen = std::move(covered).value();
  } else if (options.transitions.mode == TransitionMode::BestPair) {
    // Edges found as every local minimum (a corpus keeps them all) reduce to the paper's rule:
    // the cheapest of each clip pair, which the search sorted first.
    for (std::size_t i = 0; i < edges.size(); ++i) {
      if (i == 0 || !sameClipPair(edges[i], edges[i - 1])) chosen.push_back(edges[i]);
    }
  } else {
    chosen.assign(edges.begin(), edges.end());
  }
  for (const TransitionEdge& edge : chosen)
    connections.push_back(transitionConnection(edge));
  build.transitionCount = static_cast<std::int64_t>(chosen.size());

  auto graph = MotionGraph::build(std::move(clips), connections);
  if (!graph) return graph.status();
  build.graph = std::move(graph).value();
  auto& parameters = build.graph.parameters();
  const TransitionOptions& t = options.transitions;
  const SelfLoopOptions& loopOptions = options.loops;
  parameters["window"] = std::int64_t{t.window};
  parameters["threshold"] = t.threshold;
  parameters["transition_mode"] =
      options.targetCoverage > 0.0 ? std::string("coverage") : std::string(toString(t.mode));
  if (options.targetCoverage > 0.0) parameters["target_coverage"] = options.targetCoverage;
  parameters["neighbourhood_radius"] = std::int64_t{t.neighbourhoodRadius};
  parameters["max_edges_per_pair"] = std::int64_t{t.maxEdgesPerPair};
  parameters["features"] = options.features.describe();
  parameters["self_loops"] = options.selfLoops;
  parameters["loop_rule"] = std::string(toString(loopOptions.rule));
  parameters["loop_threshold"] = loopOptions.threshold;
  parameters["min_loop_seconds"] = loopOptions.minLoopSeconds;
  parameters["max_period_seconds"] = loopOptions.maxPeriodSeconds;
  parameters["pruned"] = false;
  progress.report(1.0, "motion graph done");
  return build;
}

}  // namespace segue
