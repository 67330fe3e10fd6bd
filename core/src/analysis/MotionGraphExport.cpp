// Motion graph JSON, GraphML and DOT writers; every file is written atomically.

#include "segue/analysis/MotionGraphExport.h"

#include <cmath>

#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "segue/util/AtomicFile.h"
#include "segue/util/NpzWriter.h"
#include "segue/util/NumberText.h"
#include "segue/util/XmlText.h"

namespace segue {
namespace {

using nlohmann::json;

constexpr const char* kConvention =
    "after source_frame, playback continues at target_frame + 1 of the target clip";

// The shortest decimal that reads back as the same float, as a double: JSON then shows
// "0.123" instead of "0.12300000339746475" and the cost still round-trips exactly.
double shortestDecimal(float value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (error != std::errc()) return static_cast<double>(value);
  double result = 0.0;
  std::from_chars(buffer, end, result);
  return result;
}

json parameterToJson(const GraphParameter& parameter) {
  return std::visit([](const auto& value) { return json(value); }, parameter);
}

json nodeToJson(const GraphNode& node, std::size_t id) {
  return json{{"id", id},
              {"clip", node.clip},
              {"first_frame", node.firstFrame},
              {"last_frame", node.lastFrame}};
}

// A DOT string: printable UTF-8 (no NUL or other control character), at most 4,096 bytes, well
// under Graphviz's limit of 16,384 characters per string.
std::string dotQuoted(std::string_view raw) {
  constexpr std::size_t kMaxLabelBytes = 4096;
  const std::string text = shortenedUtf8(raw, kMaxLabelBytes);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '\r' || c == '\t') {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// Parameter names become XML key ids and DOT attribute names: letters, digits, underscores.
std::string identifier(std::string_view name) {
  std::string out;
  for (char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    out += plain ? c : '_';
  }
  return out;
}

const char* graphMLType(const GraphParameter& parameter) {
  switch (parameter.index()) {
    case 0:
      return "boolean";
    case 1:
      return "long";
    case 2:
      return "double";
    default:
      return "string";
  }
}

std::string parameterText(const GraphParameter& parameter) {
  struct Visitor {
    std::string operator()(bool value) const { return value ? "true" : "false"; }
    std::string operator()(std::int64_t value) const { return std::to_string(value); }
    std::string operator()(double value) const { return shortestText(value); }
    std::string operator()(const std::string& value) const { return value; }
  };
  return std::visit(Visitor{}, parameter);
}

}  // namespace

std::string motionGraphToJson(const MotionGraph& graph, const PruneReport* pruning,
                              const GraphConnectivity* connectivity) {
  json root;
  root["format"] = kMotionGraphFormatName;
  root["version"] = kMotionGraphFormatVersion;
  root["connection_convention"] = kConvention;
  json parameters = json::object();
  for (const auto& [key, value] : graph.parameters())
    parameters[key] = parameterToJson(value);
  root["parameters"] = parameters;
  json clips = json::array();
  for (const MotionGraphClip& clip : graph.clips()) {
    clips.push_back({{"name", clip.name}, {"frames", clip.frameCount}, {"fps", clip.fps}});
  }
  root["clips"] = clips;
  json nodes = json::array();
  for (std::size_t n = 0; n < graph.nodes().size(); ++n) {
    nodes.push_back(nodeToJson(graph.nodes()[n], n));
  }
  root["nodes"] = nodes;
  json edges = json::array();
  for (std::size_t e = 0; e < graph.edges().size(); ++e) {
    const GraphEdge& edge = graph.edges()[e];
    edges.push_back({{"id", e},
                     {"kind", toString(edge.kind)},
                     {"source", edge.source},
                     {"target", edge.target},
                     {"source_clip", edge.sourceClip},
                     {"source_frame", edge.sourceFrame},
                     {"target_clip", edge.targetClip},
                     {"target_frame", edge.targetFrame},
                     {"cost", shortestDecimal(edge.cost)}});
  }
  root["edges"] = edges;
  if (pruning != nullptr) {
    json pruned = json::array();
    for (const GraphNode& node : pruning->prunedNodes) {
      pruned.push_back(
          {{"clip", node.clip}, {"first_frame", node.firstFrame}, {"last_frame", node.lastFrame}});
    }
    root["pruning"] = {{"components", pruning->componentCount},
                       {"cyclic_components", pruning->cyclicComponentCount},
                       {"kept_nodes", pruning->keptNodes},
                       {"kept_edges", pruning->keptEdges},
                       {"kept_frames", pruning->keptFrames},
                       {"pruned_edges", pruning->prunedEdges},
                       {"pruned_frames", pruning->prunedFrames},
                       {"pruned_nodes", pruned}};
  }
  if (connectivity != nullptr) {
    const GraphConnectivity& c = *connectivity;
    auto cost = [](double value) { return std::isfinite(value) ? json(value) : json(nullptr); };
    root["connectivity"] = {{"frames", c.frames},
                            {"scc_frames", c.sccFrames},
                            {"scc_frame_share", c.frameShare()},
                            {"clips", c.clips},
                            {"scc_clips", c.sccClips},
                            {"scc_clip_share", c.clipShare()},
                            {"nodes", c.nodes},
                            {"scc_nodes", c.sccNodes},
                            {"scc_self_loops", c.sccSelfLoops},
                            {"scc_transitions", c.sccTransitions},
                            {"scc_cost",
                             {{"min", cost(c.costMin)},
                              {"median", cost(c.costMedian)},
                              {"p90", cost(c.costP90)},
                              {"max", cost(c.costMax)},
                              {"mean", cost(c.costMean)}}}};
  }
  return root.dump(2) + "\n";
}

std::string motionGraphToGraphML(const MotionGraph& graph) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\"\n"
         "    xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
         "    xsi:schemaLocation=\"http://graphml.graphdrawing.org/xmlns "
         "http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd\">\n";
  for (const auto& [key, value] : graph.parameters()) {
    out << "  <key id=\"p_" << identifier(key) << "\" for=\"graph\" attr.name=\"" << xmlEscaped(key)
        << "\" attr.type=\"" << graphMLType(value) << "\"/>\n";
  }
  out << "  <key id=\"clip\" for=\"node\" attr.name=\"clip\" attr.type=\"string\"/>\n"
         "  <key id=\"clip_index\" for=\"node\" attr.name=\"clip_index\" attr.type=\"int\"/>\n"
         "  <key id=\"first_frame\" for=\"node\" attr.name=\"first_frame\" attr.type=\"long\"/>\n"
         "  <key id=\"last_frame\" for=\"node\" attr.name=\"last_frame\" attr.type=\"long\"/>\n"
         "  <key id=\"seconds\" for=\"node\" attr.name=\"seconds\" attr.type=\"double\"/>\n"
         "  <key id=\"kind\" for=\"edge\" attr.name=\"kind\" attr.type=\"string\"/>\n"
         "  <key id=\"cost\" for=\"edge\" attr.name=\"cost\" attr.type=\"double\"/>\n"
         "  <key id=\"source_frame\" for=\"edge\" attr.name=\"source_frame\" "
         "attr.type=\"long\"/>\n"
         "  <key id=\"target_frame\" for=\"edge\" attr.name=\"target_frame\" "
         "attr.type=\"long\"/>\n"
         "  <graph id=\"motion_graph\" edgedefault=\"directed\">\n";
  for (const auto& [key, value] : graph.parameters()) {
    out << "    <data key=\"p_" << identifier(key) << "\">" << xmlEscaped(parameterText(value))
        << "</data>\n";
  }
  for (std::size_t n = 0; n < graph.nodes().size(); ++n) {
    const GraphNode& node = graph.nodes()[n];
    const MotionGraphClip& clip = graph.clips()[static_cast<std::size_t>(node.clip)];
    out << "    <node id=\"n" << n << "\">"
        << "<data key=\"clip\">" << xmlEscaped(clip.name) << "</data>"
        << "<data key=\"clip_index\">" << node.clip << "</data>"
        << "<data key=\"first_frame\">" << node.firstFrame << "</data>"
        << "<data key=\"last_frame\">" << node.lastFrame << "</data>"
        << "<data key=\"seconds\">"
        << shortestText(static_cast<double>(node.frameCount()) / clip.fps) << "</data>"
        << "</node>\n";
  }
  for (std::size_t e = 0; e < graph.edges().size(); ++e) {
    const GraphEdge& edge = graph.edges()[e];
    out << "    <edge id=\"e" << e << "\" source=\"n" << edge.source << "\" target=\"n"
        << edge.target << "\">"
        << "<data key=\"kind\">" << toString(edge.kind) << "</data>"
        << "<data key=\"cost\">" << shortestText(shortestDecimal(edge.cost)) << "</data>"
        << "<data key=\"source_frame\">" << edge.sourceFrame << "</data>"
        << "<data key=\"target_frame\">" << edge.targetFrame << "</data>"
        << "</edge>\n";
  }
  out << "  </graph>\n</graphml>\n";
  return out.str();
}

std::string motionGraphToDot(const MotionGraph& graph) {
  std::ostringstream out;
  out << "// Segue motion graph: " << kConvention << "\n";
  out << "digraph motion_graph {\n";
  std::string label;
  for (const auto& [key, value] : graph.parameters()) {
    label += key + " = " + parameterText(value) + "\n";
  }
  if (!label.empty()) out << "  graph [labelloc=t, label=" << dotQuoted(label) << "];\n";
  out << "  node [shape=box];\n";
  for (std::size_t n = 0; n < graph.nodes().size(); ++n) {
    const GraphNode& node = graph.nodes()[n];
    const MotionGraphClip& clip = graph.clips()[static_cast<std::size_t>(node.clip)];
    out << "  n" << n << " [label="
        << dotQuoted(clip.name + "\n" + std::to_string(node.firstFrame) + ".." +
                     std::to_string(node.lastFrame))
        << ", clip=" << dotQuoted(clip.name) << ", first_frame=" << node.firstFrame
        << ", last_frame=" << node.lastFrame << "];\n";
  }
  for (const GraphEdge& edge : graph.edges()) {
    // The paper's figure: transitions solid, self-loops dotted; continuations grey.
    const char* style = edge.kind == EdgeKind::SelfLoop ? "dotted" : "solid";
    const char* color = edge.kind == EdgeKind::Continuation ? "gray50" : "black";
    const std::string cost = shortestText(shortestDecimal(edge.cost));
    out << "  n" << edge.source << " -> n" << edge.target << " [kind=" << toString(edge.kind)
        << ", cost=" << cost << ", source_frame=" << edge.sourceFrame
        << ", target_frame=" << edge.targetFrame << ", style=" << style << ", color=" << color;
    if (edge.kind != EdgeKind::Continuation) out << ", label=" << dotQuoted(cost);
    out << "];\n";
  }
  out << "}\n";
  return out.str();
}

Status writeMotionGraphJson(const MotionGraph& graph, const std::filesystem::path& file,
                            const PruneReport* pruning, const GraphConnectivity* connectivity) {
  return writeFileAtomically(file, motionGraphToJson(graph, pruning, connectivity));
}

Status writeMotionGraphGraphML(const MotionGraph& graph, const std::filesystem::path& file) {
  return writeFileAtomically(file, motionGraphToGraphML(graph));
}

Status writeMotionGraphDot(const MotionGraph& graph, const std::filesystem::path& file) {
  return writeFileAtomically(file, motionGraphToDot(graph));
}

Status writeMotionGraphArchive(const MotionGraph& graph, const std::filesystem::path& file) {
  std::vector<std::string> clipNames;
  std::vector<std::int64_t> clipFrames;
  std::vector<double> clipFps;
  for (const MotionGraphClip& clip : graph.clips()) {
    clipNames.push_back(clip.name);
    clipFrames.push_back(clip.frameCount);
    clipFps.push_back(clip.fps);
  }
  std::vector<std::int64_t> nodes;
  for (const GraphNode& node : graph.nodes())
    nodes.insert(nodes.end(), {node.clip, node.firstFrame, node.lastFrame});
  std::vector<std::int32_t> edges;
  std::vector<std::uint8_t> kinds;
  std::vector<std::int64_t> frames;
  std::vector<float> costs;
  for (const GraphEdge& edge : graph.edges()) {
    edges.insert(edges.end(), {edge.source, edge.target});
    kinds.push_back(static_cast<std::uint8_t>(edge.kind));
    frames.insert(frames.end(),
                  {edge.sourceClip, edge.sourceFrame, edge.targetClip, edge.targetFrame});
    costs.push_back(edge.cost);
  }
  const auto clipCount = static_cast<std::int64_t>(graph.clips().size());
  const std::int64_t nodeCount = graph.nodeCount();
  const std::int64_t edgeCount = graph.edgeCount();
  std::vector<std::string> kindNames;
  for (const EdgeKind kind : {EdgeKind::Continuation, EdgeKind::SelfLoop, EdgeKind::Transition})
    kindNames.emplace_back(toString(kind));

  NpzWriter archive;
  archive.addStrings("clip_names", clipNames);
  archive.addInt64("clip_frames", clipFrames, {clipCount});
  archive.addFloat64("clip_fps", clipFps, {clipCount});
  archive.addInt64("nodes", nodes, {nodeCount, 3});
  archive.addInt32("edges", edges, {edgeCount, 2});
  archive.addUint8("edge_kinds", kinds, {edgeCount});
  archive.addStrings("edge_kind_names", kindNames);
  archive.addInt64("edge_frames", frames, {edgeCount, 4});
  archive.addFloat32("edge_costs", costs, {edgeCount});
  return archive.write(file);
}

}  // namespace segue
