// Motion graph JSON (read and write), GraphML and DOT, all written atomically.

#include "segue/analysis/MotionGraphExport.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

namespace segue {
namespace {

using nlohmann::json;

constexpr const char* kFormatName = "segue.motion_graph";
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

std::string formatNumber(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return error == std::errc() ? std::string(buffer, end) : std::to_string(value);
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

std::string xmlEscaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string dotQuoted(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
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
    std::string operator()(double value) const { return formatNumber(value); }
    std::string operator()(const std::string& value) const { return value; }
  };
  return std::visit(Visitor{}, parameter);
}

// --- JSON reading helpers: every miss names the field and what was expected.

Status missing(const std::string& source, const std::string& field, const std::string& expected) {
  return Status(StatusCode::Malformed, "expected " + expected,
                Location{.file = source, .field = field});
}

Result<std::int64_t> integerField(const json& object, const char* key, const std::string& source,
                                  const std::string& where) {
  const auto found = object.find(key);
  if (found == object.end() || !found->is_number_integer()) {
    return missing(source, where + "." + key, "an integer");
  }
  return found->get<std::int64_t>();
}

Result<double> numberField(const json& object, const char* key, const std::string& source,
                           const std::string& where) {
  const auto found = object.find(key);
  if (found == object.end() || !found->is_number()) {
    return missing(source, where + "." + key, "a number");
  }
  return found->get<double>();
}

Result<std::string> stringField(const json& object, const char* key, const std::string& source,
                                const std::string& where) {
  const auto found = object.find(key);
  if (found == object.end() || !found->is_string()) {
    return missing(source, where + "." + key, "a string");
  }
  return found->get<std::string>();
}

bool fitsInt(std::int64_t value) {
  return value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max();
}

Result<std::vector<MotionGraphClip>> readClips(const json& root, const std::string& source) {
  const auto found = root.find("clips");
  if (found == root.end() || !found->is_array()) return missing(source, "clips", "an array");
  std::vector<MotionGraphClip> clips;
  for (std::size_t c = 0; c < found->size(); ++c) {
    const json& entry = (*found)[c];
    const std::string where = "clips[" + std::to_string(c) + "]";
    if (!entry.is_object()) return missing(source, where, "an object");
    auto name = stringField(entry, "name", source, where);
    if (!name) return name.status();
    auto frames = integerField(entry, "frames", source, where);
    if (!frames) return frames.status();
    auto fps = numberField(entry, "fps", source, where);
    if (!fps) return fps.status();
    clips.push_back({*name, *frames, *fps});
  }
  return clips;
}

Result<std::vector<GraphNode>> readNodes(const json& root, const std::string& source) {
  const auto found = root.find("nodes");
  if (found == root.end() || !found->is_array()) return missing(source, "nodes", "an array");
  std::vector<GraphNode> nodes;
  for (std::size_t n = 0; n < found->size(); ++n) {
    const json& entry = (*found)[n];
    const std::string where = "nodes[" + std::to_string(n) + "]";
    if (!entry.is_object()) return missing(source, where, "an object");
    auto id = integerField(entry, "id", source, where);
    if (!id) return id.status();
    if (*id != static_cast<std::int64_t>(n)) {
      return missing(source, where + ".id", "id " + std::to_string(n) + " (nodes in id order)");
    }
    auto clip = integerField(entry, "clip", source, where);
    if (!clip) return clip.status();
    auto first = integerField(entry, "first_frame", source, where);
    if (!first) return first.status();
    auto last = integerField(entry, "last_frame", source, where);
    if (!last) return last.status();
    if (!fitsInt(*clip)) return missing(source, where + ".clip", "a clip index");
    nodes.push_back({static_cast<int>(*clip), *first, *last});
  }
  return nodes;
}

Result<std::vector<GraphEdge>> readEdges(const json& root, const std::string& source) {
  const auto found = root.find("edges");
  if (found == root.end() || !found->is_array()) return missing(source, "edges", "an array");
  std::vector<GraphEdge> edges;
  for (std::size_t e = 0; e < found->size(); ++e) {
    const json& entry = (*found)[e];
    const std::string where = "edges[" + std::to_string(e) + "]";
    if (!entry.is_object()) return missing(source, where, "an object");
    auto kindText = stringField(entry, "kind", source, where);
    if (!kindText) return kindText.status();
    const auto kind = edgeKindFromString(*kindText);
    if (!kind) {
      return missing(source, where + ".kind", "continuation, self_loop or transition");
    }
    GraphEdge edge;
    edge.kind = *kind;
    std::int64_t numbers[6] = {};
    const char* keys[6] = {"source",       "target",      "source_clip",
                           "source_frame", "target_clip", "target_frame"};
    for (int k = 0; k < 6; ++k) {
      auto value = integerField(entry, keys[k], source, where);
      if (!value) return value.status();
      numbers[k] = *value;
    }
    if (!fitsInt(numbers[0]) || !fitsInt(numbers[1]) || !fitsInt(numbers[2]) ||
        !fitsInt(numbers[4])) {
      return missing(source, where, "node and clip indices in range");
    }
    edge.source = static_cast<int>(numbers[0]);
    edge.target = static_cast<int>(numbers[1]);
    edge.sourceClip = static_cast<int>(numbers[2]);
    edge.sourceFrame = numbers[3];
    edge.targetClip = static_cast<int>(numbers[4]);
    edge.targetFrame = numbers[5];
    auto cost = numberField(entry, "cost", source, where);
    if (!cost) return cost.status();
    edge.cost = static_cast<float>(*cost);
    edges.push_back(edge);
  }
  return edges;
}

Status readParameters(const json& root, const std::string& source, MotionGraph& graph) {
  const auto found = root.find("parameters");
  if (found == root.end()) return Status::ok();
  if (!found->is_object()) return missing(source, "parameters", "an object");
  for (const auto& [key, value] : found->items()) {
    if (value.is_boolean()) {
      graph.parameters()[key] = value.get<bool>();
    } else if (value.is_number_integer()) {
      graph.parameters()[key] = value.get<std::int64_t>();
    } else if (value.is_number()) {
      graph.parameters()[key] = value.get<double>();
    } else if (value.is_string()) {
      graph.parameters()[key] = value.get<std::string>();
    } else {
      return missing(source, "parameters." + key, "a boolean, number or string");
    }
  }
  return Status::ok();
}

}  // namespace

std::string motionGraphToJson(const MotionGraph& graph, const PruneReport* pruning) {
  json root;
  root["format"] = kFormatName;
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
        << formatNumber(static_cast<double>(node.frameCount()) / clip.fps) << "</data>"
        << "</node>\n";
  }
  for (std::size_t e = 0; e < graph.edges().size(); ++e) {
    const GraphEdge& edge = graph.edges()[e];
    out << "    <edge id=\"e" << e << "\" source=\"n" << edge.source << "\" target=\"n"
        << edge.target << "\">"
        << "<data key=\"kind\">" << toString(edge.kind) << "</data>"
        << "<data key=\"cost\">" << formatNumber(shortestDecimal(edge.cost)) << "</data>"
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
    const std::string cost = formatNumber(shortestDecimal(edge.cost));
    out << "  n" << edge.source << " -> n" << edge.target << " [kind=" << toString(edge.kind)
        << ", cost=" << cost << ", source_frame=" << edge.sourceFrame
        << ", target_frame=" << edge.targetFrame << ", style=" << style << ", color=" << color;
    if (edge.kind != EdgeKind::Continuation) out << ", label=" << dotQuoted(cost);
    out << "];\n";
  }
  out << "}\n";
  return out.str();
}

Status writeFileAtomically(const std::filesystem::path& file, std::string_view contents) {
  const std::filesystem::path folder =
      file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  std::random_device device;
  const std::filesystem::path temporary =
      folder / ("." + file.filename().string() + ".tmp-" + std::to_string(device()));
  const auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return Status(StatusCode::IoError, what + ": " + reason, Location{.file = file.string()});
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail("cannot create a temporary file beside it");
  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      return fail("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    return fail("fsync failed");
  }
  if (::close(fd) != 0) return fail("close failed");
  if (::rename(temporary.c_str(), file.c_str()) != 0) return fail("rename failed");
  return Status::ok();
}

Status writeMotionGraphJson(const MotionGraph& graph, const std::filesystem::path& file,
                            const PruneReport* pruning) {
  return writeFileAtomically(file, motionGraphToJson(graph, pruning));
}

Status writeMotionGraphGraphML(const MotionGraph& graph, const std::filesystem::path& file) {
  return writeFileAtomically(file, motionGraphToGraphML(graph));
}

Status writeMotionGraphDot(const MotionGraph& graph, const std::filesystem::path& file) {
  return writeFileAtomically(file, motionGraphToDot(graph));
}

Result<MotionGraph> parseMotionGraphJson(std::string_view text, const std::string& sourceName) {
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& error) {
    const auto byte = std::min<std::size_t>(error.byte, text.size());
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n');
    return Status(StatusCode::Malformed, std::string("not valid JSON: ") + error.what(),
                  Location{.file = sourceName, .line = line});
  }
  if (!root.is_object()) return missing(sourceName, "", "a JSON object");
  auto format = stringField(root, "format", sourceName, "");
  if (!format || *format != kFormatName) {
    return missing(sourceName, "format", std::string("\"") + kFormatName + "\"");
  }
  auto version = integerField(root, "version", sourceName, "");
  if (!version) return version.status();
  if (*version != kMotionGraphFormatVersion) {
    return Status(StatusCode::Unsupported,
                  "motion graph format version " + std::to_string(*version) +
                      "; this build reads version " + std::to_string(kMotionGraphFormatVersion),
                  Location{.file = sourceName, .field = "version"});
  }
  auto clips = readClips(root, sourceName);
  if (!clips) return clips.status();
  auto nodes = readNodes(root, sourceName);
  if (!nodes) return nodes.status();
  auto edges = readEdges(root, sourceName);
  if (!edges) return edges.status();
  auto graph = MotionGraph::fromParts(std::move(*clips), std::move(*nodes), std::move(*edges));
  if (!graph) {
    Status status = graph.status();
    return status.within(Location{.file = sourceName});
  }
  SEGUE_RETURN_IF_ERROR(readParameters(root, sourceName, *graph));
  return graph;
}

Result<MotionGraph> readMotionGraphJson(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    return Status(std::filesystem::exists(file) ? StatusCode::IoError : StatusCode::NotFound,
                  "cannot open the motion graph file", Location{.file = file.string()});
  }
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) {
    return Status(StatusCode::IoError, "read failed", Location{.file = file.string()});
  }
  return parseMotionGraphJson(contents.str(), file.string());
}

}  // namespace segue
