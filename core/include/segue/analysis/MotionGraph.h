#pragma once
// The motion graph (the motion-graph paper §3.2, after Kovar et al. 2002): nodes are clip segments,
// edges are the ways playback may go on from the end of a segment, i.e. into the next segment of
// the same clip, back through a self-loop, or across a transition into another clip.
//
// Connection convention, shared by every edge: "after source frame s, continue as if at target
// frame t", so the frame shown after s is t + 1. Matched frames s and t are near-identical
// poses, so showing t itself after s would repeat a pose. Hence every connection cuts its
// source clip after s and its target clip after t, and segments run between cuts.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "segue/analysis/TransitionEdges.h"
#include "segue/util/Status.h"

namespace segue {

enum class EdgeKind : std::uint8_t {
  Continuation,  // the next segment of the same clip (cost 0)
  SelfLoop,      // a jump back within one clip (the motion-graph paper's self-loop)
  Transition,    // a jump into another clip, or elsewhere in the same clip
};
const char* toString(EdgeKind kind);  // "continuation", "self_loop", "transition"
std::optional<EdgeKind> edgeKindFromString(std::string_view text);

struct MotionGraphClip {
  std::string name;
  std::int64_t frameCount = 0;
  double fps = 30.0;
  bool operator==(const MotionGraphClip&) const = default;
};

// A connection to build the graph from (continuations are implied by the cuts).
struct GraphConnection {
  EdgeKind kind = EdgeKind::Transition;
  int sourceClip = 0;
  std::int64_t sourceFrame = 0;
  int targetClip = 0;
  std::int64_t targetFrame = 0;
  float cost = 0.0F;  // DistMotion of the matched pair
  bool operator==(const GraphConnection&) const = default;
};

// A self-loop over frames loopStart < loopEnd of one clip (DistMotion(loopStart, loopEnd)
// small): after loopEnd playback continues at loopStart + 1, so the loop plays
// loopStart + 1 .. loopEnd, loopEnd - loopStart frames. A detected SelfLoop (SelfLoop.h) maps
// as selfLoopConnection(clip, loop.to, loop.from, loop.cost).
GraphConnection selfLoopConnection(int clip, std::int64_t loopStart, std::int64_t loopEnd,
                                   float cost);
GraphConnection transitionConnection(const TransitionEdge& edge);

struct GraphNode {
  int clip = 0;
  std::int64_t firstFrame = 0;
  std::int64_t lastFrame = 0;  // inclusive
  std::int64_t frameCount() const { return lastFrame - firstFrame + 1; }
  bool operator==(const GraphNode&) const = default;
};

struct GraphEdge {
  EdgeKind kind = EdgeKind::Continuation;
  int source = 0;  // node index; its last frame is sourceFrame
  int target = 0;  // node index; its first frame is targetFrame + 1
  int sourceClip = 0;
  std::int64_t sourceFrame = 0;
  int targetClip = 0;
  std::int64_t targetFrame = 0;
  float cost = 0.0F;
  bool operator==(const GraphEdge&) const = default;
};

// The parameters that produced a graph, kept with it (exported with it, shown by the GUI).
using GraphParameter = std::variant<bool, std::int64_t, double, std::string>;

// What keeping the largest strongly connected component removed.
struct PruneReport {
  int componentCount = 0;        // strongly connected components before pruning
  int cyclicComponentCount = 0;  // those a walk can stay in forever (hold at least one edge)
  int keptNodes = 0;
  int keptEdges = 0;
  std::int64_t keptFrames = 0;
  std::vector<GraphNode> prunedNodes;
  int prunedEdges = 0;
  std::int64_t prunedFrames = 0;
};

// How much of the captured motion a walk can reach: the largest strongly connected component
// (the one pruning keeps) against the whole graph, and what its jumps cost.
struct GraphConnectivity {
  std::int64_t frames = 0;     // of the whole graph
  std::int64_t sccFrames = 0;  // of the largest strongly connected component
  int clips = 0;
  int sccClips = 0;  // clips with at least one node in it
  int nodes = 0;
  int sccNodes = 0;
  int sccSelfLoops = 0;
  int sccTransitions = 0;
  // DistMotion of its self-loops and transitions (NaN when it has none).
  double costMin = 0.0;
  double costMedian = 0.0;
  double costP90 = 0.0;
  double costMax = 0.0;
  double costMean = 0.0;
  double frameShare() const {
    return frames > 0 ? static_cast<double>(sccFrames) / static_cast<double>(frames) : 0.0;
  }
  double clipShare() const {
    return clips > 0 ? static_cast<double>(sccClips) / static_cast<double>(clips) : 0.0;
  }
};

class MotionGraph;
GraphConnectivity connectivityOf(const MotionGraph& graph);
// The same from `largest`, the graph's largestStronglyConnectedComponent() already computed.
GraphConnectivity connectivityOf(const MotionGraph& graph, const MotionGraph& largest);

class MotionGraph {
 public:
  MotionGraph() = default;

  // Cuts every clip at its connections, adds continuations between consecutive segments and
  // one edge per distinct connection (duplicates keep the cheapest). Checks clip indices,
  // frames (a target frame needs a next frame) and costs (finite, >= 0).
  static Result<MotionGraph> build(std::vector<MotionGraphClip> clips,
                                   std::span<const GraphConnection> connections);
  // Reassembles a graph from stored parts (a file); checks that they are consistent.
  static Result<MotionGraph> fromParts(std::vector<MotionGraphClip> clips,
                                       std::vector<GraphNode> nodes, std::vector<GraphEdge> edges);

  const std::vector<MotionGraphClip>& clips() const { return clips_; }
  const std::vector<GraphNode>& nodes() const { return nodes_; }
  const std::vector<GraphEdge>& edges() const { return edges_; }
  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  int edgeCount() const { return static_cast<int>(edges_.size()); }
  bool empty() const { return nodes_.empty(); }
  std::int64_t totalFrames() const;
  int edgeCount(EdgeKind kind) const;

  // Indices into edges() of the edges leaving `node`, ordered by target node.
  std::span<const int> outgoing(int node) const;
  std::optional<int> nodeContaining(int clip, std::int64_t frame) const;
  // The edge leaving (sourceClip, sourceFrame) for (targetClip, targetFrame), if any.
  std::optional<int> findEdge(int sourceClip, std::int64_t sourceFrame, int targetClip,
                              std::int64_t targetFrame) const;

  // Component index of every node (Tarjan's algorithm, iterative: no recursion depth limit).
  std::vector<int> stronglyConnectedComponents(int* componentCount = nullptr) const;
  // The component a walk can stay in longest: among components holding at least one edge, the
  // one with the most frames, then the most nodes, then the lowest first node. Every other
  // node, and every edge touching one, is removed. Empty when the graph has no cycle.
  MotionGraph largestStronglyConnectedComponent(PruneReport* report = nullptr) const;

  std::map<std::string, GraphParameter>& parameters() { return parameters_; }
  const std::map<std::string, GraphParameter>& parameters() const { return parameters_; }

 private:
  void indexEdges();

  std::vector<MotionGraphClip> clips_;
  std::vector<GraphNode> nodes_;    // grouped by clip, ascending frames within a clip
  std::vector<GraphEdge> edges_;    // ordered by source node, then target node, then kind
  std::vector<int> clipFirstNode_;  // clips + 1 offsets into nodes_
  std::vector<int> outgoingOffsets_;
  std::vector<int> outgoingEdges_;
  std::map<std::string, GraphParameter> parameters_;
};

}  // namespace segue
