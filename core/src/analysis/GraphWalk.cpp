// Walks through a motion graph: parsing, random walks, stitching into one track.

#include "segue/analysis/GraphWalk.h"

#include <charconv>
#include <cmath>

namespace segue {
namespace {

// splitmix64: tiny, seedable, identical on every platform.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }

 private:
  std::uint64_t state_;
};

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

std::optional<std::int64_t> parseInteger(std::string_view text) {
  text = trimmed(text);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::optional<int> clipIndex(const MotionGraph& graph, std::string_view name) {
  for (std::size_t c = 0; c < graph.clips().size(); ++c) {
    if (graph.clips()[c].name == name) return static_cast<int>(c);
  }
  const auto index = parseInteger(name);
  if (index && *index >= 0 && *index < static_cast<std::int64_t>(graph.clips().size())) {
    return static_cast<int>(*index);
  }
  return std::nullopt;
}

std::string segmentLabel(const MotionGraph& graph, const WalkSegment& segment, std::size_t index) {
  const std::string clip =
      segment.clip >= 0 && segment.clip < static_cast<int>(graph.clips().size())
          ? graph.clips()[static_cast<std::size_t>(segment.clip)].name
          : std::to_string(segment.clip);
  return "walk segment " + std::to_string(index) + " (" + clip + ":" +
         std::to_string(segment.firstFrame) + "-" + std::to_string(segment.lastFrame) + ")";
}

// True when frames first..last of `clip` all lie on nodes of the graph.
bool coveredByNodes(const MotionGraph& graph, const WalkSegment& segment) {
  auto node = graph.nodeContaining(segment.clip, segment.firstFrame);
  while (node) {
    const GraphNode& current = graph.nodes()[static_cast<std::size_t>(*node)];
    if (current.lastFrame >= segment.lastFrame) return true;
    node = graph.nodeContaining(segment.clip, current.lastFrame + 1);
  }
  return false;
}

}  // namespace

std::int64_t GraphWalk::frameCount() const {
  std::int64_t frames = 0;
  for (const WalkSegment& segment : segments)
    frames += segment.frameCount();
  return frames;
}

std::string GraphWalk::describe(const MotionGraph& graph) const {
  std::string text;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const WalkSegment& segment = segments[s];
    if (s > 0) text += " > ";
    text += graph.clips()[static_cast<std::size_t>(segment.clip)].name + ":" +
            std::to_string(segment.firstFrame) + "-" + std::to_string(segment.lastFrame);
  }
  return text;
}

Status resolveGraphWalk(GraphWalk& walk, const MotionGraph& graph) {
  if (walk.segments.empty()) return Status(StatusCode::InvalidArgument, "the walk has no segments");
  const int clipCount = static_cast<int>(graph.clips().size());
  for (std::size_t s = 0; s < walk.segments.size(); ++s) {
    const WalkSegment& segment = walk.segments[s];
    if (segment.clip < 0 || segment.clip >= clipCount) {
      return Status(StatusCode::InvalidArgument,
                    segmentLabel(graph, segment, s) + " names no clip of the graph");
    }
    if (segment.firstFrame < 0 || segment.lastFrame < segment.firstFrame ||
        segment.lastFrame >= graph.clips()[static_cast<std::size_t>(segment.clip)].frameCount) {
      return Status(
          StatusCode::InvalidArgument,
          segmentLabel(graph, segment, s) + " is not a frame range of its clip (0.." +
              std::to_string(graph.clips()[static_cast<std::size_t>(segment.clip)].frameCount - 1) +
              ")");
    }
    if (!coveredByNodes(graph, segment)) {
      return Status(StatusCode::InvalidArgument,
                    segmentLabel(graph, segment, s) +
                        " plays frames that are not in the graph (pruned or never part of it)");
    }
  }
  walk.connections.clear();
  for (std::size_t s = 0; s + 1 < walk.segments.size(); ++s) {
    const WalkSegment& from = walk.segments[s];
    const WalkSegment& to = walk.segments[s + 1];
    if (from.clip == to.clip && to.firstFrame == from.lastFrame + 1) {
      walk.connections.push_back({EdgeKind::Continuation, 0.0F});  // plain playback
      continue;
    }
    const auto edge = graph.findEdge(from.clip, from.lastFrame, to.clip, to.firstFrame - 1);
    if (!edge) {
      return Status(StatusCode::InvalidArgument,
                    "no graph edge joins " + segmentLabel(graph, from, s) + " to " +
                        segmentLabel(graph, to, s + 1) +
                        " (an edge after frame s into frame t continues at t + 1)");
    }
    const GraphEdge& found = graph.edges()[static_cast<std::size_t>(*edge)];
    walk.connections.push_back({found.kind, found.cost});
  }
  return Status::ok();
}

Result<GraphWalk> parseGraphWalk(std::string_view spec, const MotionGraph& graph) {
  GraphWalk walk;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t end = spec.find_first_of(",>", start);
    const std::string_view item = trimmed(
        spec.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    start = end == std::string_view::npos ? spec.size() + 1 : end + 1;
    if (item.empty()) continue;
    const std::size_t colon = item.rfind(':');
    const std::size_t dash = colon == std::string_view::npos ? colon : item.find('-', colon);
    const auto bad = [&](const std::string& why) {
      return Status(StatusCode::InvalidArgument,
                    "walk item '" + std::string(item) + "': " + why +
                        " (expected clip:first-last, e.g. stretching:120-245)");
    };
    if (colon == std::string_view::npos || dash == std::string_view::npos)
      return bad("not clip:first-last");
    const auto clip = clipIndex(graph, trimmed(item.substr(0, colon)));
    if (!clip) return bad("no clip of that name in the graph");
    const auto first = parseInteger(item.substr(colon + 1, dash - colon - 1));
    const auto last = parseInteger(item.substr(dash + 1));
    if (!first || !last) return bad("frames are not integers");
    walk.segments.push_back({*clip, *first, *last});
  }
  SEGUE_RETURN_IF_ERROR(resolveGraphWalk(walk, graph));
  return walk;
}

Status RandomWalkOptions::validate() const {
  if (segments < 1) {
    return Status(StatusCode::InvalidArgument,
                  "a walk needs at least 1 segment, got " + std::to_string(segments));
  }
  return Status::ok();
}

Result<GraphWalk> randomGraphWalk(const MotionGraph& graph, const RandomWalkOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (graph.empty()) {
    return Status(StatusCode::InvalidArgument,
                  "the motion graph is empty: there is nothing to walk");
  }
  if (options.startNode < 0 || options.startNode >= graph.nodeCount()) {
    return Status(StatusCode::InvalidArgument, "start node " + std::to_string(options.startNode) +
                                                   " is not a node of the graph (0.." +
                                                   std::to_string(graph.nodeCount() - 1) + ")");
  }
  SplitMix64 random(options.seed);
  GraphWalk walk;
  int node = options.startNode;
  const GraphNode& start = graph.nodes()[static_cast<std::size_t>(node)];
  WalkSegment current{start.clip, start.firstFrame, start.lastFrame};
  while (true) {
    const std::span<const int> out = graph.outgoing(node);
    if (out.empty()) break;
    const GraphEdge& edge =
        graph.edges()[static_cast<std::size_t>(out[random.next() % out.size()])];
    const GraphNode& next = graph.nodes()[static_cast<std::size_t>(edge.target)];
    node = edge.target;
    if (edge.kind == EdgeKind::Continuation) {
      current.lastFrame = next.lastFrame;
      continue;
    }
    if (static_cast<int>(walk.segments.size()) + 1 == options.segments) break;
    walk.segments.push_back(current);
    walk.connections.push_back({edge.kind, edge.cost});
    current = {next.clip, next.firstFrame, next.lastFrame};
  }
  walk.segments.push_back(current);
  return walk;
}

Result<StitchedWalk> stitchGraphWalk(const GraphWalk& walk, const MotionGraph& graph,
                                     std::span<const SkeletonTrack* const> clipTracks,
                                     const StitchOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.smoothing.validate());
  if (walk.segments.empty()) return Status(StatusCode::InvalidArgument, "the walk has no segments");
  if (walk.connections.size() + 1 != walk.segments.size()) {
    return Status(StatusCode::InvalidArgument,
                  "the walk has " + std::to_string(walk.segments.size()) + " segments but " +
                      std::to_string(walk.connections.size()) + " connections; resolve it first");
  }
  if (clipTracks.size() != graph.clips().size()) {
    return Status(
        StatusCode::InvalidArgument,
        "stitching needs one track per graph clip: " + std::to_string(graph.clips().size()) +
            " clips, " + std::to_string(clipTracks.size()) + " tracks");
  }
  const WalkSegment& first = walk.segments.front();
  const SkeletonTrack* reference = clipTracks[static_cast<std::size_t>(first.clip)];
  const double fps = graph.clips()[static_cast<std::size_t>(first.clip)].fps;
  for (std::size_t s = 0; s < walk.segments.size(); ++s) {
    const WalkSegment& segment = walk.segments[s];
    if (segment.clip < 0 || segment.clip >= static_cast<int>(clipTracks.size())) {
      return Status(StatusCode::InvalidArgument,
                    segmentLabel(graph, segment, s) + " names no clip");
    }
    const MotionGraphClip& clip = graph.clips()[static_cast<std::size_t>(segment.clip)];
    const SkeletonTrack* track = clipTracks[static_cast<std::size_t>(segment.clip)];
    if (track == nullptr || track->frameCount() != clip.frameCount) {
      return Status(StatusCode::InvalidArgument, "the track given for clip '" + clip.name +
                                                     "' does not have its " +
                                                     std::to_string(clip.frameCount) + " frames");
    }
    if (segment.firstFrame < 0 || segment.lastFrame < segment.firstFrame ||
        segment.lastFrame >= clip.frameCount) {
      return Status(StatusCode::InvalidArgument,
                    segmentLabel(graph, segment, s) + " is not a frame range of its clip");
    }
    if (!(track->jointSet() == reference->jointSet())) {
      return Status(StatusCode::InvalidArgument,
                    "clip '" + clip.name + "' uses joint set '" + track->jointSet().name() +
                        "' but the walk began on '" + reference->jointSet().name() +
                        "'; one stitched track needs one skeleton");
    }
    // Nominal rates measured from timestamps differ in the last digits (30.21 vs 30.11 Hz for
    // two Kinect recordings); 1% keeps those together and refuses 25 vs 30 Hz.
    if (std::abs(clip.fps - fps) > 0.01 * fps) {
      return Status(StatusCode::InvalidArgument,
                    "clip '" + clip.name + "' runs at " + std::to_string(clip.fps) +
                        " fps but the walk began at " + std::to_string(fps) +
                        " fps; stitching needs one frame rate");
    }
  }

  SkeletonTrack raw(options.trackName, TrackRole::Derived, reference->jointSetPtr());
  raw.reserve(walk.frameCount());
  std::vector<StitchedSeam> seams;
  std::int64_t stitched = 0;
  for (std::size_t s = 0; s < walk.segments.size(); ++s) {
    const WalkSegment& segment = walk.segments[s];
    const SkeletonTrack& track = *clipTracks[static_cast<std::size_t>(segment.clip)];
    if (s > 0 && walk.connections[s - 1].kind != EdgeKind::Continuation) {
      seams.push_back({stitched - 1, static_cast<int>(s - 1), 0, 0});
    }
    for (std::int64_t f = segment.firstFrame; f <= segment.lastFrame; ++f, ++stitched) {
      raw.appendFrame(static_cast<double>(stitched) / fps, track.positions(f), track.states(f),
                      track.confidences(f));
    }
  }

  SkeletonTrack smoothed = raw;
  if (options.smoothing.replacedFrames > 0 && !seams.empty()) {
    std::vector<std::int64_t> seamFrames;
    for (const StitchedSeam& seam : seams)
      seamFrames.push_back(seam.frame);
    auto applied = smoothConnections(smoothed, seamFrames, options.smoothing);
    if (!applied) return applied.status();
    for (std::size_t i = 0; i < seams.size(); ++i) {
      seams[i].replacedEachSide = (*applied)[i].replacedEachSide;
      seams[i].jointsSmoothed = (*applied)[i].jointsSmoothed;
    }
  }
  return StitchedWalk{std::move(raw), std::move(smoothed), std::move(seams)};
}

}  // namespace segue
