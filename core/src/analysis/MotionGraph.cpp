// Motion graph construction from connections, and pruning to the largest strongly connected
// component.

#include "segue/analysis/MotionGraph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

namespace segue {
namespace {

std::string clipLabel(const std::vector<MotionGraphClip>& clips, int clip) {
  return "clip " + std::to_string(clip) + " (" + clips[static_cast<std::size_t>(clip)].name + ")";
}

Status checkClips(const std::vector<MotionGraphClip>& clips) {
  std::set<std::string> names;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const MotionGraphClip& clip = clips[c];
    const std::string what = "clip " + std::to_string(c);
    if (clip.name.empty()) return Status(StatusCode::InvalidArgument, what + " has no name");
    if (!names.insert(clip.name).second) {
      return Status(StatusCode::InvalidArgument,
                    what + ": clip name '" + clip.name + "' is used twice");
    }
    if (clip.frameCount < 1) {
      return Status(StatusCode::InvalidArgument, what + " (" + clip.name + ") has no frames");
    }
    if (!(clip.fps > 0.0) || !std::isfinite(clip.fps)) {
      return Status(StatusCode::InvalidArgument,
                    what + " (" + clip.name + ") needs a positive frame rate");
    }
  }
  return Status::ok();
}

Status checkConnection(const std::vector<MotionGraphClip>& clips, const GraphConnection& c,
                       std::size_t index) {
  const std::string what = "connection " + std::to_string(index);
  const int clipCount = static_cast<int>(clips.size());
  if (c.kind == EdgeKind::Continuation) {
    return Status(StatusCode::InvalidArgument,
                  what + " is a continuation; those follow from the cuts and are not given");
  }
  if (c.sourceClip < 0 || c.sourceClip >= clipCount || c.targetClip < 0 ||
      c.targetClip >= clipCount) {
    return Status(StatusCode::InvalidArgument,
                  what + " names clip " + std::to_string(c.sourceClip) + " -> " +
                      std::to_string(c.targetClip) + " of " + std::to_string(clipCount));
  }
  if (c.kind == EdgeKind::SelfLoop && c.sourceClip != c.targetClip) {
    return Status(StatusCode::InvalidArgument, what + " is a self-loop between two clips");
  }
  const std::int64_t sourceFrames = clips[static_cast<std::size_t>(c.sourceClip)].frameCount;
  const std::int64_t targetFrames = clips[static_cast<std::size_t>(c.targetClip)].frameCount;
  if (c.sourceFrame < 0 || c.sourceFrame >= sourceFrames) {
    return Status(StatusCode::InvalidArgument, what + ": source frame " +
                                                   std::to_string(c.sourceFrame) + " is outside " +
                                                   clipLabel(clips, c.sourceClip) + ", frames 0.." +
                                                   std::to_string(sourceFrames - 1));
  }
  // Playback continues at targetFrame + 1, which must exist.
  if (c.targetFrame < 0 || c.targetFrame + 1 >= targetFrames) {
    return Status(StatusCode::InvalidArgument,
                  what + ": target frame " + std::to_string(c.targetFrame) + " must lie in 0.." +
                      std::to_string(targetFrames - 2) + " of " + clipLabel(clips, c.targetClip) +
                      " (playback goes on at the frame after it)");
  }
  if (!std::isfinite(c.cost) || c.cost < 0.0F) {
    return Status(StatusCode::InvalidArgument,
                  what + ": cost must be a finite DistMotion >= 0, got " + std::to_string(c.cost));
  }
  return Status::ok();
}

bool edgeOrder(const GraphEdge& a, const GraphEdge& b) {
  return std::tie(a.source, a.target, a.kind, a.cost, a.sourceFrame, a.targetFrame) <
         std::tie(b.source, b.target, b.kind, b.cost, b.sourceFrame, b.targetFrame);
}

}  // namespace

const char* toString(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::Continuation:
      return "continuation";
    case EdgeKind::SelfLoop:
      return "self_loop";
    case EdgeKind::Transition:
      return "transition";
  }
  return "transition";
}

std::optional<EdgeKind> edgeKindFromString(std::string_view text) {
  for (EdgeKind kind : {EdgeKind::Continuation, EdgeKind::SelfLoop, EdgeKind::Transition}) {
    if (text == toString(kind)) return kind;
  }
  return std::nullopt;
}

GraphConnection selfLoopConnection(int clip, std::int64_t loopStart, std::int64_t loopEnd,
                                   float cost) {
  return GraphConnection{.kind = EdgeKind::SelfLoop,
                         .sourceClip = clip,
                         .sourceFrame = loopEnd,
                         .targetClip = clip,
                         .targetFrame = loopStart,
                         .cost = cost};
}

GraphConnection transitionConnection(const TransitionEdge& edge) {
  return GraphConnection{.kind = EdgeKind::Transition,
                         .sourceClip = edge.sourceClip,
                         .sourceFrame = edge.sourceFrame,
                         .targetClip = edge.targetClip,
                         .targetFrame = edge.targetFrame,
                         .cost = edge.cost};
}

Result<MotionGraph> MotionGraph::build(std::vector<MotionGraphClip> clips,
                                       std::span<const GraphConnection> connections) {
  SEGUE_RETURN_IF_ERROR(checkClips(clips));
  for (std::size_t i = 0; i < connections.size(); ++i) {
    SEGUE_RETURN_IF_ERROR(checkConnection(clips, connections[i], i));
  }

  // Cut after every source frame and every target frame ("after c" = between c and c + 1).
  std::vector<std::set<std::int64_t>> cuts(clips.size());
  for (const GraphConnection& c : connections) {
    const auto source = static_cast<std::size_t>(c.sourceClip);
    if (c.sourceFrame + 1 < clips[source].frameCount) cuts[source].insert(c.sourceFrame);
    cuts[static_cast<std::size_t>(c.targetClip)].insert(c.targetFrame);
  }

  MotionGraph graph;
  graph.clipFirstNode_.push_back(0);
  for (std::size_t clip = 0; clip < clips.size(); ++clip) {
    std::int64_t first = 0;
    for (std::int64_t cut : cuts[clip]) {
      graph.nodes_.push_back({static_cast<int>(clip), first, cut});
      first = cut + 1;
    }
    graph.nodes_.push_back({static_cast<int>(clip), first, clips[clip].frameCount - 1});
    graph.clipFirstNode_.push_back(static_cast<int>(graph.nodes_.size()));
  }
  graph.clips_ = std::move(clips);

  for (std::size_t clip = 0; clip < graph.clips_.size(); ++clip) {
    for (int n = graph.clipFirstNode_[clip]; n + 1 < graph.clipFirstNode_[clip + 1]; ++n) {
      const GraphNode& node = graph.nodes_[static_cast<std::size_t>(n)];
      graph.edges_.push_back({EdgeKind::Continuation, n, n + 1, node.clip, node.lastFrame,
                              node.clip, node.lastFrame, 0.0F});
    }
  }
  for (const GraphConnection& c : connections) {
    const auto source = graph.nodeContaining(c.sourceClip, c.sourceFrame);
    const auto target = graph.nodeContaining(c.targetClip, c.targetFrame + 1);
    assert(source && target);
    graph.edges_.push_back({c.kind, *source, *target, c.sourceClip, c.sourceFrame, c.targetClip,
                            c.targetFrame, c.cost});
  }
  // One edge per (source frame, target frame): the cheapest, a self-loop before a transition.
  std::sort(graph.edges_.begin(), graph.edges_.end(), [](const GraphEdge& a, const GraphEdge& b) {
    return std::tie(a.source, a.target, a.sourceFrame, a.targetFrame, a.cost, a.kind) <
           std::tie(b.source, b.target, b.sourceFrame, b.targetFrame, b.cost, b.kind);
  });
  graph.edges_.erase(std::unique(graph.edges_.begin(), graph.edges_.end(),
                                 [](const GraphEdge& a, const GraphEdge& b) {
                                   return a.source == b.source && a.target == b.target &&
                                          a.sourceFrame == b.sourceFrame &&
                                          a.targetFrame == b.targetFrame;
                                 }),
                     graph.edges_.end());
  std::sort(graph.edges_.begin(), graph.edges_.end(), edgeOrder);
  graph.indexEdges();
  return graph;
}

Result<MotionGraph> MotionGraph::fromParts(std::vector<MotionGraphClip> clips,
                                           std::vector<GraphNode> nodes,
                                           std::vector<GraphEdge> edges) {
  SEGUE_RETURN_IF_ERROR(checkClips(clips));
  const int clipCount = static_cast<int>(clips.size());
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const GraphNode& node = nodes[n];
    const std::string what = "node " + std::to_string(n);
    if (node.clip < 0 || node.clip >= clipCount) {
      return Status(StatusCode::Malformed, what + " names clip " + std::to_string(node.clip) +
                                               " of " + std::to_string(clipCount));
    }
    const std::int64_t frames = clips[static_cast<std::size_t>(node.clip)].frameCount;
    if (node.firstFrame < 0 || node.lastFrame < node.firstFrame || node.lastFrame >= frames) {
      return Status(StatusCode::Malformed, what + " spans frames " +
                                               std::to_string(node.firstFrame) + ".." +
                                               std::to_string(node.lastFrame) + " of a clip with " +
                                               std::to_string(frames) + " frames");
    }
    if (n > 0) {
      const GraphNode& previous = nodes[n - 1];
      const bool ordered = previous.clip < node.clip ||
                           (previous.clip == node.clip && previous.lastFrame < node.firstFrame);
      if (!ordered) {
        return Status(StatusCode::Malformed,
                      what + " overlaps or precedes node " + std::to_string(n - 1) +
                          "; nodes must be grouped by clip in ascending frames");
      }
    }
  }
  const int nodeCount = static_cast<int>(nodes.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const GraphEdge& edge = edges[e];
    const std::string what = "edge " + std::to_string(e);
    if (edge.source < 0 || edge.source >= nodeCount || edge.target < 0 ||
        edge.target >= nodeCount) {
      return Status(StatusCode::Malformed, what + " joins nodes " + std::to_string(edge.source) +
                                               " -> " + std::to_string(edge.target) + " of " +
                                               std::to_string(nodeCount));
    }
    const GraphNode& source = nodes[static_cast<std::size_t>(edge.source)];
    const GraphNode& target = nodes[static_cast<std::size_t>(edge.target)];
    if (edge.sourceClip != source.clip || edge.sourceFrame != source.lastFrame ||
        edge.targetClip != target.clip || edge.targetFrame + 1 != target.firstFrame) {
      return Status(StatusCode::Malformed,
                    what +
                        " must leave its source node after its last frame and enter its "
                        "target node at its first frame (target frame + 1)");
    }
    if (!std::isfinite(edge.cost) || edge.cost < 0.0F) {
      return Status(StatusCode::Malformed, what + " has a cost that is not a finite value >= 0");
    }
    if (edge.kind == EdgeKind::Continuation &&
        (edge.sourceClip != edge.targetClip || edge.sourceFrame != edge.targetFrame)) {
      return Status(StatusCode::Malformed,
                    what + " is a continuation that does not join adjacent segments of one clip");
    }
  }

  MotionGraph graph;
  graph.clips_ = std::move(clips);
  graph.nodes_ = std::move(nodes);
  graph.edges_ = std::move(edges);
  graph.clipFirstNode_.assign(graph.clips_.size() + 1, 0);
  for (const GraphNode& node : graph.nodes_)
    ++graph.clipFirstNode_[static_cast<std::size_t>(node.clip) + 1];
  for (std::size_t c = 1; c < graph.clipFirstNode_.size(); ++c) {
    graph.clipFirstNode_[c] += graph.clipFirstNode_[c - 1];
  }
  std::sort(graph.edges_.begin(), graph.edges_.end(), edgeOrder);
  graph.indexEdges();
  return graph;
}

void MotionGraph::indexEdges() {
  outgoingOffsets_.assign(nodes_.size() + 1, 0);
  for (const GraphEdge& edge : edges_)
    ++outgoingOffsets_[static_cast<std::size_t>(edge.source) + 1];
  for (std::size_t n = 1; n < outgoingOffsets_.size(); ++n) {
    outgoingOffsets_[n] += outgoingOffsets_[n - 1];
  }
  // edges_ is sorted by source node, so each node's edges are one contiguous run.
  outgoingEdges_.resize(edges_.size());
  for (std::size_t e = 0; e < edges_.size(); ++e)
    outgoingEdges_[e] = static_cast<int>(e);
}

std::int64_t MotionGraph::totalFrames() const {
  std::int64_t frames = 0;
  for (const GraphNode& node : nodes_)
    frames += node.frameCount();
  return frames;
}

int MotionGraph::edgeCount(EdgeKind kind) const {
  return static_cast<int>(std::count_if(edges_.begin(), edges_.end(),
                                        [kind](const GraphEdge& e) { return e.kind == kind; }));
}

std::span<const int> MotionGraph::outgoing(int node) const {
  const auto begin = static_cast<std::size_t>(outgoingOffsets_[static_cast<std::size_t>(node)]);
  const auto end = static_cast<std::size_t>(outgoingOffsets_[static_cast<std::size_t>(node) + 1]);
  return {outgoingEdges_.data() + begin, end - begin};
}

std::optional<int> MotionGraph::nodeContaining(int clip, std::int64_t frame) const {
  if (clip < 0 || static_cast<std::size_t>(clip) + 1 >= clipFirstNode_.size()) return std::nullopt;
  const auto first = nodes_.begin() + clipFirstNode_[static_cast<std::size_t>(clip)];
  const auto last = nodes_.begin() + clipFirstNode_[static_cast<std::size_t>(clip) + 1];
  // The first node whose last frame is at or after `frame`.
  const auto found = std::lower_bound(
      first, last, frame, [](const GraphNode& node, std::int64_t f) { return node.lastFrame < f; });
  if (found == last || found->firstFrame > frame) return std::nullopt;
  return static_cast<int>(found - nodes_.begin());
}

std::optional<int> MotionGraph::findEdge(int sourceClip, std::int64_t sourceFrame, int targetClip,
                                         std::int64_t targetFrame) const {
  const auto source = nodeContaining(sourceClip, sourceFrame);
  if (!source || nodes_[static_cast<std::size_t>(*source)].lastFrame != sourceFrame) {
    return std::nullopt;
  }
  for (int e : outgoing(*source)) {
    const GraphEdge& edge = edges_[static_cast<std::size_t>(e)];
    if (edge.targetClip == targetClip && edge.targetFrame == targetFrame) return e;
  }
  return std::nullopt;
}

std::vector<int> MotionGraph::stronglyConnectedComponents(int* componentCount) const {
  const std::size_t n = nodes_.size();
  constexpr int kUnvisited = -1;
  std::vector<int> index(n, kUnvisited);
  std::vector<int> lowLink(n, 0);
  std::vector<char> onStack(n, 0);
  std::vector<int> component(n, -1);
  std::vector<int> stack;
  // The explicit call stack of Tarjan's depth-first search: node and next outgoing position.
  std::vector<std::pair<int, std::size_t>> calls;
  int nextIndex = 0;
  int components = 0;

  for (std::size_t root = 0; root < n; ++root) {
    if (index[root] != kUnvisited) continue;
    const auto visit = [&](int node) {
      index[static_cast<std::size_t>(node)] = lowLink[static_cast<std::size_t>(node)] = nextIndex++;
      stack.push_back(node);
      onStack[static_cast<std::size_t>(node)] = 1;
      calls.emplace_back(node, 0);
    };
    visit(static_cast<int>(root));
    while (!calls.empty()) {
      auto& [node, position] = calls.back();
      const auto u = static_cast<std::size_t>(node);
      const std::span<const int> out = outgoing(node);
      if (position < out.size()) {
        const int w = edges_[static_cast<std::size_t>(out[position])].target;
        ++position;
        if (index[static_cast<std::size_t>(w)] == kUnvisited) {
          visit(w);  // invalidates `node`/`position`; the loop re-reads calls.back()
        } else if (onStack[static_cast<std::size_t>(w)] != 0) {
          lowLink[u] = std::min(lowLink[u], index[static_cast<std::size_t>(w)]);
        }
        continue;
      }
      const int finished = node;
      calls.pop_back();
      const auto f = static_cast<std::size_t>(finished);
      if (!calls.empty()) {
        const auto parent = static_cast<std::size_t>(calls.back().first);
        lowLink[parent] = std::min(lowLink[parent], lowLink[f]);
      }
      if (lowLink[f] == index[f]) {
        int member = -1;
        do {
          member = stack.back();
          stack.pop_back();
          onStack[static_cast<std::size_t>(member)] = 0;
          component[static_cast<std::size_t>(member)] = components;
        } while (member != finished);
        ++components;
      }
    }
  }
  if (componentCount != nullptr) *componentCount = components;
  return component;
}

MotionGraph MotionGraph::largestStronglyConnectedComponent(PruneReport* report) const {
  int componentCount = 0;
  const std::vector<int> component = stronglyConnectedComponents(&componentCount);

  struct Size {
    std::int64_t frames = 0;
    int nodes = 0;
    int firstNode = -1;
    bool cyclic = false;
  };
  std::vector<Size> sizes(static_cast<std::size_t>(componentCount));
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    Size& size = sizes[static_cast<std::size_t>(component[n])];
    size.frames += nodes_[n].frameCount();
    ++size.nodes;
    if (size.firstNode < 0) size.firstNode = static_cast<int>(n);
  }
  for (const GraphEdge& edge : edges_) {
    const int c = component[static_cast<std::size_t>(edge.source)];
    if (c == component[static_cast<std::size_t>(edge.target)])
      sizes[static_cast<std::size_t>(c)].cyclic = true;
  }
  int best = -1;
  for (int c = 0; c < componentCount; ++c) {
    const Size& candidate = sizes[static_cast<std::size_t>(c)];
    if (!candidate.cyclic) continue;
    if (best < 0) {
      best = c;
      continue;
    }
    const Size& current = sizes[static_cast<std::size_t>(best)];
    if (std::make_tuple(candidate.frames, candidate.nodes, -candidate.firstNode) >
        std::make_tuple(current.frames, current.nodes, -current.firstNode)) {
      best = c;
    }
  }

  MotionGraph kept;
  kept.clips_ = clips_;
  kept.parameters_ = parameters_;
  std::vector<int> renumbered(nodes_.size(), -1);
  PruneReport summary;
  summary.componentCount = componentCount;
  summary.cyclicComponentCount = static_cast<int>(
      std::count_if(sizes.begin(), sizes.end(), [](const Size& s) { return s.cyclic; }));
  kept.clipFirstNode_.assign(clips_.size() + 1, 0);
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    if (best >= 0 && component[n] == best) {
      renumbered[n] = static_cast<int>(kept.nodes_.size());
      kept.nodes_.push_back(nodes_[n]);
      ++kept.clipFirstNode_[static_cast<std::size_t>(nodes_[n].clip) + 1];
      summary.keptFrames += nodes_[n].frameCount();
    } else {
      summary.prunedNodes.push_back(nodes_[n]);
      summary.prunedFrames += nodes_[n].frameCount();
    }
  }
  for (std::size_t c = 1; c < kept.clipFirstNode_.size(); ++c) {
    kept.clipFirstNode_[c] += kept.clipFirstNode_[c - 1];
  }
  for (const GraphEdge& edge : edges_) {
    const int source = renumbered[static_cast<std::size_t>(edge.source)];
    const int target = renumbered[static_cast<std::size_t>(edge.target)];
    if (source < 0 || target < 0) {
      ++summary.prunedEdges;
      continue;
    }
    GraphEdge copy = edge;
    copy.source = source;
    copy.target = target;
    kept.edges_.push_back(copy);
  }
  std::sort(kept.edges_.begin(), kept.edges_.end(), edgeOrder);
  kept.indexEdges();
  summary.keptNodes = kept.nodeCount();
  summary.keptEdges = kept.edgeCount();
  if (report != nullptr) *report = std::move(summary);
  return kept;
}

GraphConnectivity connectivityOf(const MotionGraph& graph) {
  return connectivityOf(graph, graph.largestStronglyConnectedComponent());
}

GraphConnectivity connectivityOf(const MotionGraph& graph, const MotionGraph& largest) {
  GraphConnectivity summary;
  summary.frames = graph.totalFrames();
  summary.clips = static_cast<int>(graph.clips().size());
  summary.nodes = graph.nodeCount();
  summary.sccFrames = largest.totalFrames();
  summary.sccNodes = largest.nodeCount();
  std::vector<char> clipSeen(graph.clips().size(), 0);
  for (const GraphNode& node : largest.nodes())
    clipSeen[static_cast<std::size_t>(node.clip)] = 1;
  summary.sccClips = static_cast<int>(std::count(clipSeen.begin(), clipSeen.end(), 1));
  std::vector<double> costs;
  for (const GraphEdge& edge : largest.edges()) {
    if (edge.kind == EdgeKind::Continuation) continue;
    (edge.kind == EdgeKind::SelfLoop ? summary.sccSelfLoops : summary.sccTransitions) += 1;
    costs.push_back(static_cast<double>(edge.cost));
  }
  if (costs.empty()) {
    const double none = std::numeric_limits<double>::quiet_NaN();
    summary.costMin = summary.costMedian = summary.costP90 = summary.costMax = summary.costMean =
        none;
    return summary;
  }
  std::sort(costs.begin(), costs.end());
  const auto at = [&costs](double fraction) {
    return costs[static_cast<std::size_t>(
        std::lround(fraction * static_cast<double>(costs.size() - 1)))];
  };
  summary.costMin = costs.front();
  summary.costMedian = at(0.5);
  summary.costP90 = at(0.9);
  summary.costMax = costs.back();
  double sum = 0.0;
  for (const double cost : costs)
    sum += cost;
  summary.costMean = sum / static_cast<double>(costs.size());
  return summary;
}

}  // namespace segue
