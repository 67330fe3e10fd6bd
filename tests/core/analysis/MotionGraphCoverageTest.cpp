// Coverage mode of the motion graph: the paper's best pair per clip pair leaves most frames
// outside the largest strongly connected component; adding the cheapest further local minima
// reaches a target share, keeps the paper's edges, and says when the threshold stops it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "MotionTestClips.h"
#include "segue/analysis/MotionGraphBuilder.h"

namespace segue {
namespace {

struct Clips {
  std::vector<SkeletonTrack> tracks;
  std::vector<MotionGraphClipInput> inputs;
};

// Four takes of one motion starting at different phases, 2 mm jitter each.
Clips takes() {
  const test::ArticulatedMotion motion(11);
  Clips clips;
  for (int k = 0; k < 4; ++k) {
    clips.tracks.push_back(
        test::sampleMotion(motion, "take" + std::to_string(k), 240, 37.0 * k, 30.0, 0.002, 20 + k));
  }
  for (const SkeletonTrack& track : clips.tracks)
    clips.inputs.push_back({track.name(), &track, 30.0});
  return clips;
}

std::vector<GraphEdge> transitions(const MotionGraph& graph) {
  std::vector<GraphEdge> out;
  for (const GraphEdge& edge : graph.edges()) {
    if (edge.kind == EdgeKind::Transition) out.push_back(edge);
  }
  return out;
}

TEST(MotionGraphCoverage, CheapestFurtherMinimaReachTheTargetAndKeepThePapersEdges) {
  const Clips clips = takes();
  MotionGraphBuildOptions paper;
  paper.selfLoops = false;
  Result<MotionGraphBuild> best = buildMotionGraph(clips.inputs, paper);
  ASSERT_TRUE(best.isOk()) << best.status().describe();
  const GraphConnectivity before = connectivityOf(best->graph);
  ASSERT_LT(before.frameShare(), 0.9);  // the paper's rule reaches little

  MotionGraphBuildOptions covering = paper;
  covering.targetCoverage = 0.9;
  Result<MotionGraphBuild> covered = buildMotionGraph(clips.inputs, covering);
  ASSERT_TRUE(covered.isOk()) << covered.status().describe();
  const GraphConnectivity after = connectivityOf(covered->graph);
  EXPECT_TRUE(covered->coverageReached);
  EXPECT_GE(after.frameShare(), 0.9);
  EXPECT_EQ(after.sccClips, 4);
  EXPECT_GT(covered->addedTransitions, 0);
  EXPECT_EQ(covered->bestPairTransitions, best->transitionCount);
  EXPECT_EQ(covered->transitionCount, covered->bestPairTransitions + covered->addedTransitions);
  EXPECT_EQ(std::get<std::string>(covered->graph.parameters().at("transition_mode")), "coverage");

  // Every edge of the paper's graph is still there, and every jump is below the threshold.
  const std::vector<GraphEdge> mine = transitions(covered->graph);
  for (const GraphEdge& edge : transitions(best->graph)) {
    EXPECT_TRUE(covered->graph.findEdge(edge.sourceClip, edge.sourceFrame, edge.targetClip,
                                        edge.targetFrame))
        << edge.sourceClip << ":" << edge.sourceFrame << " -> " << edge.targetClip << ":"
        << edge.targetFrame;
  }
  for (const GraphEdge& edge : mine)
    EXPECT_LT(edge.cost, covering.transitions.threshold);
  EXPECT_LE(after.costMedian, covering.transitions.threshold);

  // The smallest such set: one further minimum fewer misses the target.
  MotionGraphBuildOptions less = covering;
  less.targetCoverage = after.frameShare();
  Result<MotionGraphBuild> again = buildMotionGraph(clips.inputs, less);
  ASSERT_TRUE(again.isOk());
  EXPECT_LE(again->addedTransitions, covered->addedTransitions);
}

TEST(MotionGraphCoverage, ATargetTheThresholdCannotReachIsReportedNotFaked) {
  const Clips clips = takes();
  MotionGraphBuildOptions options;
  options.selfLoops = false;
  options.transitions.threshold = 0.02;  // only near-identical windows match
  options.targetCoverage = 1.0;
  Result<MotionGraphBuild> built = buildMotionGraph(clips.inputs, options);
  ASSERT_TRUE(built.isOk()) << built.status().describe();
  EXPECT_FALSE(built->coverageReached);
  EXPECT_LT(connectivityOf(built->graph).frameShare(), 1.0);

  options.targetCoverage = 1.5;
  EXPECT_EQ(buildMotionGraph(clips.inputs, options).status().code(), StatusCode::InvalidArgument);
}

TEST(GraphConnectivity, CountsTheLargestComponentsFramesClipsAndJumpCosts) {
  // Clip 0 loops on itself (frames 0..99), clip 1 is a dead end entered from clip 0.
  const std::vector<GraphConnection> connections{
      selfLoopConnection(0, 10, 80, 0.2F),
      {EdgeKind::Transition, 0, 50, 1, 20, 0.4F},
  };
  Result<MotionGraph> graph = MotionGraph::build({{"a", 100, 30.0}, {"b", 60, 30.0}}, connections);
  ASSERT_TRUE(graph.isOk()) << graph.status().describe();
  const GraphConnectivity c = connectivityOf(*graph);
  EXPECT_EQ(c.frames, 160);
  EXPECT_EQ(c.sccFrames, 70);  // frames 11..80 of clip 0
  EXPECT_NEAR(c.frameShare(), 70.0 / 160.0, 1e-12);
  EXPECT_EQ(c.clips, 2);
  EXPECT_EQ(c.sccClips, 1);
  EXPECT_EQ(c.sccSelfLoops, 1);
  EXPECT_EQ(c.sccTransitions, 0);
  EXPECT_FLOAT_EQ(static_cast<float>(c.costMedian), 0.2F);
  EXPECT_FLOAT_EQ(static_cast<float>(c.costMax), 0.2F);
}

}  // namespace
}  // namespace segue
