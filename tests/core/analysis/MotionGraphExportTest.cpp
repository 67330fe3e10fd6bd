#include "segue/analysis/MotionGraphExport.h"
#include "segue/util/AtomicFile.h"

#include <expat.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "TestPaths.h"

namespace segue {
namespace {

MotionGraph exampleGraph() {
  const std::vector<GraphConnection> connections = {
      selfLoopConnection(0, 20, 70, 0.123F),
      transitionConnection({0, 50, 1, 30, 0.2F}),
      transitionConnection({1, 60, 0, 10, 0.0734F}),
  };
  // A name that needs escaping in XML and DOT.
  auto graph =
      MotionGraph::build({{"arms <up> & \"down\"", 100, 30.0}, {"b", 80, 30.0}}, connections);
  EXPECT_TRUE(graph.isOk());
  graph->parameters()["window"] = std::int64_t{5};
  graph->parameters()["threshold"] = 0.3;
  graph->parameters()["transition_mode"] = std::string("best_pair");
  graph->parameters()["pruned"] = true;
  return std::move(graph).value();
}

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(MotionGraphExport, JsonRoundTripsExactly) {
  const test::ScratchDir scratch("graph-json");
  const MotionGraph graph = exampleGraph();
  PruneReport report;
  const MotionGraph kept = graph.largestStronglyConnectedComponent(&report);
  const auto file = scratch / "graph.json";
  ASSERT_TRUE(writeMotionGraphJson(kept, file, &report).isOk());
  auto back = readMotionGraphJson(file);
  ASSERT_TRUE(back.isOk()) << back.status().describe();
  EXPECT_EQ(back->clips(), kept.clips());
  EXPECT_EQ(back->nodes(), kept.nodes());
  EXPECT_EQ(back->edges(), kept.edges());  // costs bit-identical
  EXPECT_EQ(back->parameters(), kept.parameters());

  // The documented fields are there, costs as short decimals.
  const auto json = nlohmann::json::parse(readText(file));
  EXPECT_EQ(json["format"], "segue.motion_graph");
  EXPECT_EQ(json["version"], 1);
  EXPECT_EQ(json["nodes"].size(), 4U);
  EXPECT_EQ(json["edges"].size(), 5U);
  EXPECT_EQ(json["pruning"]["pruned_nodes"].size(), 4U);
  EXPECT_EQ(json["pruning"]["kept_frames"], 90);
  EXPECT_NE(readText(file).find("\"cost\": 0.123"), std::string::npos);
}

TEST(MotionGraphExport, JsonReaderNamesWhatIsWrong) {
  const auto expectFailure = [](const std::string& text, StatusCode code,
                                const std::string& fragment) {
    auto graph = parseMotionGraphJson(text, "g.json");
    ASSERT_FALSE(graph.isOk()) << text;
    EXPECT_EQ(graph.status().code(), code) << graph.status().describe();
    EXPECT_NE(graph.status().describe().find(fragment), std::string::npos)
        << graph.status().describe();
  };
  expectFailure("{\n\"format\": \"segue.motion_graph\",\n  \"version\": 1,,\n}",
                StatusCode::Malformed, "line 3");
  expectFailure("[]", StatusCode::Malformed, "a JSON object");
  expectFailure(R"({"format": "other", "version": 1})", StatusCode::Malformed, "format");
  expectFailure(R"({"format": "segue.motion_graph", "version": 7, "clips": [], "nodes": [],
                 "edges": []})",
                StatusCode::Unsupported, "version 7");
  expectFailure(R"({"format": "segue.motion_graph", "version": 1, "clips": [{"name": "a",
                 "frames": 10, "fps": 30}], "nodes": [{"id": 0, "clip": 0, "first_frame": 0,
                 "last_frame": 4}, {"id": 1, "clip": 0, "first_frame": 5, "last_frame": 9}],
                 "edges": [{"id": 0, "kind": "jump", "source": 0, "target": 1}]})",
                StatusCode::Malformed, "edges[0].kind");
  expectFailure(R"({"format": "segue.motion_graph", "version": 1, "clips": [{"name": "a",
                 "frames": 10, "fps": 30}], "nodes": [{"id": 0, "clip": 0, "first_frame": 0,
                 "last_frame": 4}, {"id": 1, "clip": 0, "first_frame": 5, "last_frame": 9}],
                 "edges": [{"id": 0, "kind": "continuation", "source": 0, "target": 1,
                 "source_clip": 0, "source_frame": 4, "target_clip": 0, "target_frame": 6,
                 "cost": 0}]})",
                StatusCode::Malformed, "edge 0");
  auto missing = readMotionGraphJson("/nonexistent/graph.json");
  EXPECT_EQ(missing.status().code(), StatusCode::NotFound);
}

// GraphML read with a real XML parser (expat): counts, ids, declared keys and costs.
struct GraphMLContents {
  std::set<std::string> declaredKeys;
  std::set<std::string> usedKeys;
  std::vector<std::string> nodeIds;
  std::vector<std::pair<std::string, std::string>> edges;
  std::vector<double> costs;
  std::map<std::string, std::string> nodeClips;
  std::string currentKey;
  std::string currentNode;
  std::string text;
  bool directed = false;
};

void XMLCALL startElement(void* user, const XML_Char* name, const XML_Char** attributes) {
  auto& g = *static_cast<GraphMLContents*>(user);
  std::map<std::string, std::string> a;
  for (int i = 0; attributes[i] != nullptr; i += 2)
    a[attributes[i]] = attributes[i + 1];
  const std::string element = name;
  if (element == "key") g.declaredKeys.insert(a["id"]);
  if (element == "graph") g.directed = a["edgedefault"] == "directed";
  if (element == "node") {
    g.nodeIds.push_back(a["id"]);
    g.currentNode = a["id"];
  }
  if (element == "edge") g.edges.emplace_back(a["source"], a["target"]);
  if (element == "data") {
    g.usedKeys.insert(a["key"]);
    g.currentKey = a["key"];
    g.text.clear();
  }
}

void XMLCALL endElement(void* user, const XML_Char* name) {
  auto& g = *static_cast<GraphMLContents*>(user);
  if (std::string(name) == "data") {
    if (g.currentKey == "cost") g.costs.push_back(std::stod(g.text));
    if (g.currentKey == "clip") g.nodeClips[g.currentNode] = g.text;
    g.currentKey.clear();
  }
}

void XMLCALL characters(void* user, const XML_Char* text, int length) {
  static_cast<GraphMLContents*>(user)->text.append(text, static_cast<std::size_t>(length));
}

// Parses `text` with expat into `contents`; the parser's error, empty when it is well-formed.
std::string parseGraphML(const std::string& text, GraphMLContents& contents) {
  XML_Parser parser = XML_ParserCreate("UTF-8");
  XML_SetUserData(parser, &contents);
  XML_SetElementHandler(parser, startElement, endElement);
  XML_SetCharacterDataHandler(parser, characters);
  const bool parsed =
      XML_Parse(parser, text.data(), static_cast<int>(text.size()), 1) == XML_STATUS_OK;
  const std::string error = parsed ? "" : XML_ErrorString(XML_GetErrorCode(parser));
  XML_ParserFree(parser);
  return error;
}

TEST(MotionGraphExport, GraphMLIsValidXmlWithDeclaredKeys) {
  const test::ScratchDir scratch("graph-graphml");
  const MotionGraph graph = exampleGraph();
  const auto file = scratch / "graph.graphml";
  ASSERT_TRUE(writeMotionGraphGraphML(graph, file).isOk());
  const std::string text = readText(file);

  GraphMLContents contents;
  const std::string error = parseGraphML(text, contents);
  ASSERT_TRUE(error.empty()) << error;

  EXPECT_TRUE(contents.directed);
  EXPECT_EQ(contents.nodeIds.size(), static_cast<std::size_t>(graph.nodeCount()));
  ASSERT_EQ(contents.edges.size(), static_cast<std::size_t>(graph.edgeCount()));
  for (const std::string& key : contents.usedKeys) {
    EXPECT_EQ(contents.declaredKeys.count(key), 1U) << "data key " << key << " not declared";
  }
  for (std::size_t e = 0; e < contents.edges.size(); ++e) {
    const GraphEdge& edge = graph.edges()[e];
    EXPECT_EQ(contents.edges[e].first, "n" + std::to_string(edge.source));
    EXPECT_EQ(contents.edges[e].second, "n" + std::to_string(edge.target));
    EXPECT_EQ(static_cast<float>(contents.costs[e]), edge.cost);
  }
  EXPECT_EQ(contents.nodeClips["n0"], "arms <up> & \"down\"");
}

// Minimal DOT reading: node statements "nK [" and edge statements "nA -> nB [ ... cost=X".
struct DotContents {
  int nodes = 0;
  std::vector<std::pair<int, int>> edges;
  std::vector<double> costs;
};

DotContents parseDotMinimally(const std::string& text) {
  DotContents contents;
  const std::regex node(R"(^\s*n(\d+) \[)");
  const std::regex edge(R"(^\s*n(\d+) -> n(\d+) \[.*cost=([0-9.eE+-]+))");
  std::istringstream lines(text);
  std::string line;
  std::smatch match;
  while (std::getline(lines, line)) {
    if (std::regex_search(line, match, edge)) {
      contents.edges.emplace_back(std::stoi(match[1]), std::stoi(match[2]));
      contents.costs.push_back(std::stod(match[3]));
    } else if (std::regex_search(line, match, node)) {
      ++contents.nodes;
    }
  }
  return contents;
}

TEST(MotionGraphExport, DotParsesWithTheSameNodesEdgesAndCosts) {
  const test::ScratchDir scratch("graph-dot");
  const MotionGraph graph = exampleGraph();
  const auto file = scratch / "graph.dot";
  ASSERT_TRUE(writeMotionGraphDot(graph, file).isOk());
  const std::string text = readText(file);
  // Balanced braces and quotes: a cheap well-formedness check.
  EXPECT_EQ(std::count(text.begin(), text.end(), '{'), 1);
  EXPECT_EQ(std::count(text.begin(), text.end(), '}'), 1);
  const DotContents contents = parseDotMinimally(text);
  EXPECT_EQ(contents.nodes, graph.nodeCount());
  ASSERT_EQ(contents.edges.size(), static_cast<std::size_t>(graph.edgeCount()));
  for (std::size_t e = 0; e < contents.edges.size(); ++e) {
    EXPECT_EQ(contents.edges[e].first, graph.edges()[e].source);
    EXPECT_EQ(contents.edges[e].second, graph.edges()[e].target);
    EXPECT_EQ(static_cast<float>(contents.costs[e]), graph.edges()[e].cost);
  }
}

TEST(MotionGraphExport, DotIsAcceptedByGraphviz) {
  // Where Graphviz is installed, its own parser must accept the file and see the same graph.
  if (std::system("command -v dot > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Graphviz 'dot' is not installed; the DOT file is checked by the minimal "
                    "parser of DotParsesWithTheSameNodesEdgesAndCosts only";
  }
  const test::ScratchDir scratch("graph-dot-graphviz");
  const MotionGraph graph = exampleGraph();
  const auto file = scratch / "graph.dot";
  ASSERT_TRUE(writeMotionGraphDot(graph, file).isOk());
  const auto plain = scratch / "graph.plain";
  const std::string command = "dot -Tplain '" + file.string() + "' > '" + plain.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << "dot rejected the file";
  int dotNodes = 0;
  int dotEdges = 0;
  std::istringstream lines(readText(plain));
  std::string line;
  while (std::getline(lines, line)) {
    dotNodes += line.rfind("node ", 0) == 0 ? 1 : 0;
    dotEdges += line.rfind("edge ", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(dotNodes, graph.nodeCount());
  EXPECT_EQ(dotEdges, graph.edgeCount());
}

// Capture names are whatever a file or a user called them: a bell (U+0007), a NUL, bytes that
// are not UTF-8, 100,000 characters. GraphML must stay XML that expat parses, DOT a file that
// Graphviz accepts (its strings hold at most 16,384 characters).
TEST(MotionGraphExport, HostileNamesKeepEveryFormatValid) {
  const std::vector<GraphConnection> connections = {transitionConnection({0, 50, 1, 30, 0.2F}),
                                                    transitionConnection({1, 20, 2, 10, 0.1F}),
                                                    transitionConnection({2, 40, 3, 5, 0.3F})};
  const std::string huge(100000, 'a');
  auto built = MotionGraph::build({{"bell\arings", 100, 30.0},
                                   {std::string("nul\0inside", 11), 80, 30.0},
                                   {"bad \xff\xfe utf-8 \xe2\x82", 60, 30.0},
                                   {huge, 60, 30.0}},
                                  connections);
  ASSERT_TRUE(built.isOk()) << built.status().describe();
  const test::ScratchDir scratch("graph-hostile-names");
  const auto graphml = scratch / "g.graphml";
  ASSERT_TRUE(writeMotionGraphGraphML(*built, graphml).isOk());
  const std::string text = readText(graphml);
  GraphMLContents contents;
  const std::string error = parseGraphML(text, contents);
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_EQ(contents.nodeIds.size(), static_cast<std::size_t>(built->nodeCount()));
  EXPECT_NE(text.find("bell\xEF\xBF\xBDrings"), std::string::npos);  // U+FFFD in its place
  EXPECT_NE(text.find(huge), std::string::npos);                     // GraphML keeps the whole name

  const auto dot = scratch / "g.dot";
  ASSERT_TRUE(writeMotionGraphDot(*built, dot).isOk());
  const std::string dotText = readText(dot);
  EXPECT_EQ(dotText.find('\0'), std::string::npos);
  EXPECT_EQ(dotText.find('\a'), std::string::npos);
  EXPECT_EQ(dotText.find(huge.substr(0, 20000)), std::string::npos);  // shortened
  if (std::system("command -v dot > /dev/null 2>&1") == 0) {
    const std::string command =
        "dot -Tplain '" + dot.string() + "' > '" + (scratch / "g.plain").string() + "' 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << readText(scratch / "g.plain");
  }
}

TEST(MotionGraphExport, WritesAreAtomic) {
  const test::ScratchDir scratch("graph-atomic");
  const auto file = scratch / "graph.json";
  ASSERT_TRUE(writeFileAtomically(file, "old contents").isOk());
  ASSERT_TRUE(writeMotionGraphJson(exampleGraph(), file).isOk());
  EXPECT_TRUE(readMotionGraphJson(file).isOk());
  // Only the file itself is left: no temporary beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(scratch.path()))
    ++entries;
  EXPECT_EQ(entries, 1);
  // A folder that does not exist: an I/O error naming the file, nothing created.
  const Status failed = writeMotionGraphDot(exampleGraph(), scratch / "missing" / "graph.dot");
  EXPECT_EQ(failed.code(), StatusCode::IoError);
  EXPECT_NE(failed.describe().find("graph.dot"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(scratch / "missing"));
}

TEST(MotionGraphExport, EmptyGraphExportsAndReadsBack) {
  const test::ScratchDir scratch("graph-empty");
  MotionGraph empty;
  ASSERT_TRUE(writeMotionGraphJson(empty, scratch / "g.json").isOk());
  auto back = readMotionGraphJson(scratch / "g.json");
  ASSERT_TRUE(back.isOk()) << back.status().describe();
  EXPECT_TRUE(back->empty());
  EXPECT_NE(motionGraphToGraphML(empty).find("</graphml>"), std::string::npos);
  EXPECT_EQ(parseDotMinimally(motionGraphToDot(empty)).nodes, 0);
}

TEST(MotionGraphJson, ANumberBeyondTheDoubleRangeIsMalformedWithItsLine) {
  const auto graph = parseMotionGraphJson("{\n\"clips\": [{\"fps\": -1e400}]}", "g.json");
  ASSERT_FALSE(graph.isOk());
  EXPECT_EQ(graph.status().code(), StatusCode::Malformed);
  EXPECT_NE(graph.status().describe().find("g.json, line 2"), std::string::npos)
      << graph.status().describe();
}

}  // namespace
}  // namespace segue
