// Motion graph JSON reading: every field checked, then the parts checked for consistency.

#include <algorithm>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "segue/analysis/MotionGraphExport.h"
#include "segue/util/JsonErrors.h"

namespace segue {
namespace {

using nlohmann::json;

// Every miss names the field and what was expected.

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
  } catch (const json::out_of_range& error) {
    const JsonNumberRangeError range = describeJsonNumberRange(text, error.what());
    return Status(StatusCode::Malformed, "not valid JSON: " + range.reason,
                  Location{.file = sourceName, .line = range.line});
  }
  if (!root.is_object()) return missing(sourceName, "", "a JSON object");
  auto format = stringField(root, "format", sourceName, "");
  if (!format || *format != kMotionGraphFormatName) {
    return missing(sourceName, "format", std::string("\"") + kMotionGraphFormatName + "\"");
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
