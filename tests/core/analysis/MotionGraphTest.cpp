#include "segue/analysis/MotionGraph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace segue {
namespace {

// Clip "a" (100 frames) with a self-loop 20..70 and a transition out after 50 into "b" (80
// frames) at 30; "b" goes back after 60 into "a" at 10.
MotionGraph exampleGraph() {
  const std::vector<GraphConnection> connections = {
      selfLoopConnection(0, 20, 70, 0.12F),
      transitionConnection({0, 50, 1, 30, 0.2F}),
      transitionConnection({1, 60, 0, 10, 0.25F}),
  };
  auto graph = MotionGraph::build({{"a", 100, 30.0}, {"b", 80, 30.0}}, connections);
  EXPECT_TRUE(graph.isOk()) << graph.status().describe();
  return std::move(graph).value();
}

TEST(MotionGraph, CutsClipsAtEveryConnectionFrame) {
  const MotionGraph graph = exampleGraph();
  // Clip a is cut after 10, 20, 50 and 70; clip b after 30 and 60.
  const std::vector<GraphNode> expected = {{0, 0, 10},  {0, 11, 20}, {0, 21, 50}, {0, 51, 70},
                                           {0, 71, 99}, {1, 0, 30},  {1, 31, 60}, {1, 61, 79}};
  EXPECT_EQ(graph.nodes(), expected);
  EXPECT_EQ(graph.totalFrames(), 180);
  EXPECT_EQ(graph.edgeCount(EdgeKind::Continuation), 6);
  EXPECT_EQ(graph.edgeCount(EdgeKind::SelfLoop), 1);
  EXPECT_EQ(graph.edgeCount(EdgeKind::Transition), 2);

  // The loop leaves node 3 (51..70) after 70 and re-enters at 21: node 2.
  const auto loop = graph.findEdge(0, 70, 0, 20);
  ASSERT_TRUE(loop);
  const GraphEdge& loopEdge = graph.edges()[static_cast<std::size_t>(*loop)];
  EXPECT_EQ(loopEdge.kind, EdgeKind::SelfLoop);
  EXPECT_EQ(loopEdge.source, 3);
  EXPECT_EQ(loopEdge.target, 2);
  EXPECT_FLOAT_EQ(loopEdge.cost, 0.12F);
  const auto across = graph.findEdge(0, 50, 1, 30);
  ASSERT_TRUE(across);
  EXPECT_EQ(graph.edges()[static_cast<std::size_t>(*across)].target, 6);
  EXPECT_FALSE(graph.findEdge(0, 49, 1, 30));

  // Every edge leaves its source after the source's last frame and enters at first frame.
  for (const GraphEdge& edge : graph.edges()) {
    EXPECT_EQ(graph.nodes()[static_cast<std::size_t>(edge.source)].lastFrame, edge.sourceFrame);
    EXPECT_EQ(graph.nodes()[static_cast<std::size_t>(edge.target)].firstFrame,
              edge.targetFrame + 1);
  }
  EXPECT_EQ(graph.nodeContaining(0, 15), 1);
  EXPECT_EQ(graph.nodeContaining(1, 79), 7);
  EXPECT_FALSE(graph.nodeContaining(1, 80));
  EXPECT_FALSE(graph.nodeContaining(2, 0));
}

TEST(MotionGraph, PruningKeepsTheLargestStronglyConnectedComponent) {
  const MotionGraph graph = exampleGraph();
  PruneReport report;
  const MotionGraph kept = graph.largestStronglyConnectedComponent(&report);
  // a:11..20 -> a:21..50 -> a:51..70 -(loop)-> a:21..50 -> b:31..60 -> a:11..20.
  const std::vector<GraphNode> expected = {{0, 11, 20}, {0, 21, 50}, {0, 51, 70}, {1, 31, 60}};
  EXPECT_EQ(kept.nodes(), expected);
  EXPECT_EQ(kept.edgeCount(), 5);
  EXPECT_EQ(kept.edgeCount(EdgeKind::Continuation), 2);
  // a:0..10 and b:0..30 have only outgoing edges, a:71..99 and b:61..79 only incoming ones.
  const std::vector<GraphNode> pruned = {{0, 0, 10}, {0, 71, 99}, {1, 0, 30}, {1, 61, 79}};
  EXPECT_EQ(report.prunedNodes, pruned);
  EXPECT_EQ(report.prunedEdges, 4);
  EXPECT_EQ(report.keptNodes, 4);
  EXPECT_EQ(report.keptEdges, 5);
  EXPECT_EQ(report.keptFrames, 10 + 30 + 20 + 30);
  EXPECT_EQ(report.prunedFrames, 180 - 90);
  EXPECT_EQ(report.componentCount, 5);
  EXPECT_EQ(report.cyclicComponentCount, 1);
  // Every kept node can go on: nothing in the pruned graph is a dead end.
  for (int n = 0; n < kept.nodeCount(); ++n)
    EXPECT_FALSE(kept.outgoing(n).empty());
  // Pruning again changes nothing.
  EXPECT_EQ(kept.largestStronglyConnectedComponent().nodes(), kept.nodes());
}

TEST(MotionGraph, LargestComponentIsTheOneWithTheMostFrames) {
  // Two separate loops: a 40-frame one in "a" and a 25-frame one in "b" (no transitions).
  const std::vector<GraphConnection> connections = {selfLoopConnection(0, 30, 70, 0.1F),
                                                    selfLoopConnection(1, 10, 35, 0.05F)};
  auto graph = MotionGraph::build({{"a", 100, 30.0}, {"b", 50, 30.0}}, connections);
  ASSERT_TRUE(graph.isOk());
  PruneReport report;
  const MotionGraph kept = graph->largestStronglyConnectedComponent(&report);
  ASSERT_EQ(kept.nodeCount(), 1);
  EXPECT_EQ(kept.nodes()[0], (GraphNode{0, 31, 70}));
  EXPECT_EQ(report.cyclicComponentCount, 2);
  EXPECT_EQ(kept.edgeCount(EdgeKind::SelfLoop), 1);
}

TEST(MotionGraph, TarjanHandlesVeryLongChainsWithoutRecursion) {
  // 200,000 one-frame nodes in a chain closed by one loop: a recursive depth-first search would
  // need 200,000 nested calls, far more than a default 8 MB stack holds.
  const std::int64_t count = 200000;
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  for (std::int64_t f = 1; f <= count; ++f)
    nodes.push_back({0, f, f});
  for (int n = 0; n + 1 < static_cast<int>(count); ++n) {
    edges.push_back({EdgeKind::Continuation, n, n + 1, 0, n + 1, 0, n + 1, 0.0F});
  }
  edges.push_back({EdgeKind::SelfLoop, static_cast<int>(count) - 1, 0, 0, count, 0, 0, 0.1F});
  auto graph = MotionGraph::fromParts({{"long", count + 1, 30.0}}, nodes, edges);
  ASSERT_TRUE(graph.isOk()) << graph.status().describe();
  int components = 0;
  const std::vector<int> component = graph->stronglyConnectedComponents(&components);
  EXPECT_EQ(components, 1);
  PruneReport report;
  EXPECT_EQ(graph->largestStronglyConnectedComponent(&report).nodeCount(), count);
  EXPECT_TRUE(report.prunedNodes.empty());
}

TEST(MotionGraph, DuplicateConnectionsKeepTheCheapest) {
  const std::vector<GraphConnection> connections = {transitionConnection({0, 40, 1, 20, 0.3F}),
                                                    transitionConnection({0, 40, 1, 20, 0.1F})};
  auto graph = MotionGraph::build({{"a", 60, 30.0}, {"b", 60, 30.0}}, connections);
  ASSERT_TRUE(graph.isOk());
  EXPECT_EQ(graph->edgeCount(EdgeKind::Transition), 1);
  EXPECT_FLOAT_EQ(graph->edges()[*graph->findEdge(0, 40, 1, 20)].cost, 0.1F);
}

TEST(MotionGraph, GraphWithoutCyclesPrunesToEmpty) {
  // One transition a -> b and nothing back: no walk can go on forever.
  auto graph =
      MotionGraph::build({{"a", 60, 30.0}, {"b", 60, 30.0}},
                         std::vector<GraphConnection>{transitionConnection({0, 40, 1, 20, 0.1F})});
  ASSERT_TRUE(graph.isOk());
  PruneReport report;
  const MotionGraph kept = graph->largestStronglyConnectedComponent(&report);
  EXPECT_TRUE(kept.empty());
  EXPECT_EQ(kept.edgeCount(), 0);
  EXPECT_EQ(report.cyclicComponentCount, 0);
  EXPECT_EQ(report.prunedNodes.size(), 4U);
  EXPECT_EQ(report.prunedFrames, 120);

  auto none = MotionGraph::build({}, {});
  ASSERT_TRUE(none.isOk());
  EXPECT_TRUE(none->empty());
  EXPECT_TRUE(none->largestStronglyConnectedComponent().empty());
}

TEST(MotionGraph, BadConnectionsAreRefusedWithTheReason) {
  const std::vector<MotionGraphClip> clips = {{"a", 50, 30.0}, {"b", 40, 30.0}};
  const auto refuse = [&](const GraphConnection& c, const std::string& fragment) {
    auto graph = MotionGraph::build(clips, std::vector<GraphConnection>{c});
    ASSERT_FALSE(graph.isOk()) << fragment;
    EXPECT_EQ(graph.status().code(), StatusCode::InvalidArgument);
    EXPECT_NE(graph.status().message().find(fragment), std::string::npos)
        << graph.status().message();
  };
  refuse(transitionConnection({0, 10, 2, 5, 0.1F}), "names clip");
  refuse(transitionConnection({0, 50, 1, 5, 0.1F}), "source frame 50");
  refuse(transitionConnection({0, 10, 1, 39, 0.1F}), "target frame 39");
  refuse(transitionConnection({0, 10, 1, -1, 0.1F}), "target frame -1");
  refuse(transitionConnection({0, 10, 1, 5, -0.1F}), "cost");
  refuse(transitionConnection({0, 10, 1, 5, std::numeric_limits<float>::quiet_NaN()}), "cost");
  GraphConnection loopAcross = selfLoopConnection(0, 5, 20, 0.1F);
  loopAcross.targetClip = 1;
  refuse(loopAcross, "self-loop between two clips");
  GraphConnection continuation = transitionConnection({0, 10, 0, 10, 0.0F});
  continuation.kind = EdgeKind::Continuation;
  refuse(continuation, "continuation");

  auto duplicateNames = MotionGraph::build({{"a", 50, 30.0}, {"a", 40, 30.0}}, {});
  ASSERT_FALSE(duplicateNames.isOk());
  EXPECT_NE(duplicateNames.status().message().find("used twice"), std::string::npos);
  auto noFrames = MotionGraph::build({{"a", 0, 30.0}}, {});
  EXPECT_FALSE(noFrames.isOk());
  auto badRate = MotionGraph::build({{"a", 10, 0.0}}, {});
  EXPECT_FALSE(badRate.isOk());
}

TEST(MotionGraph, FromPartsRejectsInconsistentParts) {
  const std::vector<MotionGraphClip> clips = {{"a", 50, 30.0}};
  const std::vector<GraphNode> nodes = {{0, 0, 19}, {0, 20, 49}};
  // Enters node 1 at frame 20 but claims target frame 25.
  auto wrongTarget =
      MotionGraph::fromParts(clips, nodes, {{EdgeKind::Transition, 0, 1, 0, 19, 0, 25, 0.1F}});
  ASSERT_FALSE(wrongTarget.isOk());
  EXPECT_EQ(wrongTarget.status().code(), StatusCode::Malformed);
  auto overlapping = MotionGraph::fromParts(clips, {{0, 0, 25}, {0, 20, 49}}, {});
  EXPECT_EQ(overlapping.status().code(), StatusCode::Malformed);
  auto outside = MotionGraph::fromParts(clips, {{0, 0, 50}}, {});
  EXPECT_EQ(outside.status().code(), StatusCode::Malformed);
  auto dangling =
      MotionGraph::fromParts(clips, nodes, {{EdgeKind::Continuation, 0, 2, 0, 19, 0, 19, 0.0F}});
  EXPECT_EQ(dangling.status().code(), StatusCode::Malformed);
  auto good =
      MotionGraph::fromParts(clips, nodes, {{EdgeKind::Continuation, 0, 1, 0, 19, 0, 19, 0.0F}});
  EXPECT_TRUE(good.isOk());
}

}  // namespace
}  // namespace segue
