#pragma once
// Walks through a motion graph and the animation they make: a walk is a list of clip segments
// joined at graph edges; stitching it concatenates the segments' skeleton frames into one
// track at the clips' frame rate, optionally smoothing every connection.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/analysis/ConnectionSmoothing.h"
#include "segue/analysis/MotionGraph.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/util/Status.h"

namespace segue {

struct WalkSegment {
  int clip = 0;
  std::int64_t firstFrame = 0;
  std::int64_t lastFrame = 0;  // inclusive
  std::int64_t frameCount() const { return lastFrame - firstFrame + 1; }
  bool operator==(const WalkSegment&) const = default;
};

// How segment i leads into segment i + 1: the graph edge taken (its kind and cost).
struct WalkConnection {
  EdgeKind kind = EdgeKind::Transition;
  float cost = 0.0F;
  bool operator==(const WalkConnection&) const = default;
};

struct GraphWalk {
  std::vector<WalkSegment> segments;
  std::vector<WalkConnection> connections;  // segments.size() - 1 of them
  std::int64_t frameCount() const;
  // "stretching:120-245 > swinging:46-300" (clip names), the format parseGraphWalk reads.
  std::string describe(const MotionGraph& graph) const;
};

// Checks that every segment lies on frames of the graph's nodes and that every junction is an
// edge of the graph: segment i ends at an edge's source frame and segment i + 1 starts at its
// target frame + 1. Fills `connections` from those edges.
Status resolveGraphWalk(GraphWalk& walk, const MotionGraph& graph);

// "clip:first-last,clip:first-last,..." with clip names (or indices) of the graph; spaces and
// ">" may separate segments too. Resolved against the graph as above.
Result<GraphWalk> parseGraphWalk(std::string_view spec, const MotionGraph& graph);

struct RandomWalkOptions {
  int segments = 4;        // segments wanted (jumps = segments - 1)
  std::uint64_t seed = 1;  // same seed, same graph -> same walk
  int startNode = 0;       // node the walk begins at (its first frame)
  Status validate() const;
};

// At the end of each node the walk takes one of its outgoing edges, each equally likely;
// continuations extend the current segment, jumps start the next. It stops when the wanted
// segments are complete, or early at a node without outgoing edges (possible only in an
// unpruned graph). The last segment ends where its node ends.
Result<GraphWalk> randomGraphWalk(const MotionGraph& graph, const RandomWalkOptions& options);

struct StitchOptions {
  ConnectionSmoothingOptions smoothing{.replacedFrames = 0};  // off unless asked
  std::string trackName = "walk";
};

// A seam of the stitched track: where a jump (self-loop or transition) joins two segments.
struct StitchedSeam {
  std::int64_t frame = 0;    // last stitched frame before the seam
  int connection = 0;        // index into GraphWalk::connections
  int replacedEachSide = 0;  // frames the smoothing replaced on each side (0 when off)
  int jointsSmoothed = 0;    // joints it replaced them for (the others lack a control frame)
};

struct StitchedWalk {
  SkeletonTrack raw;       // the plain concatenation of the segments
  SkeletonTrack smoothed;  // with connection smoothing; equal to raw when smoothing is off
  std::vector<StitchedSeam> seams;
};

// `clipTracks[c]` is the track of the graph's clip c (same frame count). All clips of the walk
// must share one joint set and one frame rate (within 1%); timestamps of the result are f / fps
// at the rate of the first segment's clip.
Result<StitchedWalk> stitchGraphWalk(const GraphWalk& walk, const MotionGraph& graph,
                                     std::span<const SkeletonTrack* const> clipTracks,
                                     const StitchOptions& options);

}  // namespace segue
