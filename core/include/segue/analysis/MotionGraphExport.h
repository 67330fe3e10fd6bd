#pragma once
// Motion graph files: JSON (Segue's own schema, docs/motion-graph.md; read back too), GraphML
// and Graphviz DOT for graph tools, NumPy arrays for Python. Files are written atomically: a
// temporary file beside the target, flushed to disk, then renamed over it, so a failed write never
// leaves half a file.

#include <filesystem>
#include <string>
#include <string_view>

#include "segue/analysis/MotionGraph.h"
#include "segue/util/Status.h"

namespace segue {

inline constexpr const char* kMotionGraphFormatName = "segue.motion_graph";
inline constexpr int kMotionGraphFormatVersion = 1;

// `pruning`, when given, is written as the "pruning" object (what the graph lost on the way);
// `connectivity` (of the graph before pruning) as the "connectivity" object.
std::string motionGraphToJson(const MotionGraph& graph, const PruneReport* pruning = nullptr,
                              const GraphConnectivity* connectivity = nullptr);
std::string motionGraphToGraphML(const MotionGraph& graph);
std::string motionGraphToDot(const MotionGraph& graph);

Status writeMotionGraphJson(const MotionGraph& graph, const std::filesystem::path& file,
                            const PruneReport* pruning = nullptr,
                            const GraphConnectivity* connectivity = nullptr);
Status writeMotionGraphGraphML(const MotionGraph& graph, const std::filesystem::path& file);
Status writeMotionGraphDot(const MotionGraph& graph, const std::filesystem::path& file);
// The graph as NumPy arrays in an .npz archive (docs/python.md):
//   clip_names str [C], clip_frames int64 [C], clip_fps float64 [C]
//   nodes int64 [V, 3]: clip, first frame, last frame (inclusive)
//   edges int32 [E, 2]: source node, target node
//   edge_kinds uint8 [E]: an index into edge_kind_names (continuation, self_loop, transition)
//   edge_frames int64 [E, 4]: source clip, source frame, target clip, target frame
//   edge_costs float32 [E]: DistMotion of the jump (0 for continuations)
Status writeMotionGraphArchive(const MotionGraph& graph, const std::filesystem::path& file);

// `sourceName` names the text in messages (usually the file).
Result<MotionGraph> parseMotionGraphJson(std::string_view text, const std::string& sourceName);
Result<MotionGraph> readMotionGraphJson(const std::filesystem::path& file);

}  // namespace segue
