#include "segue/analysis/GraphWalk.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdio>

#include "MotionTestClips.h"
#include "segue/analysis/WalkMetrics.h"

namespace segue {
namespace {

using test::ArticulatedMotion;
using test::sampleMotion;

double boneLength(const SkeletonTrack& track, std::int64_t frame, int child, int parent) {
  return (track.position(frame, child) - track.position(frame, parent)).cast<double>().norm();
}

// Clip "a" and clip "b" play the same motion, but b holds its forearms differently (a pose
// discontinuity at any a -> b seam); b's frame f is a's frame f in time.
struct TwoClips {
  SkeletonTrack a;
  SkeletonTrack b;
  MotionGraph graph;
  std::vector<const SkeletonTrack*> tracks() const { return {&a, &b}; }
};

TwoClips twoClips(double armPhaseOffset) {
  const ArticulatedMotion motion(81);
  SkeletonTrack a = sampleMotion(motion, "a", 200);
  SkeletonTrack b = sampleMotion(motion, "b", 200, 0.0, 30.0, 0.0, 7, armPhaseOffset);
  // a -> b after frame 99 (b continues at 100), b -> a after 159 (a continues at 40), and a
  // self-loop in a from 90 back to 50 (a continues at 51).
  const std::vector<GraphConnection> connections = {transitionConnection({0, 99, 1, 99, 0.2F}),
                                                    transitionConnection({1, 159, 0, 39, 0.3F}),
                                                    selfLoopConnection(0, 50, 90, 0.1F)};
  auto graph = MotionGraph::build({{"a", 200, 30.0}, {"b", 200, 30.0}}, connections);
  EXPECT_TRUE(graph.isOk()) << graph.status().describe();
  return {std::move(a), std::move(b), std::move(graph).value()};
}

TEST(ConnectionSmoothing, NaturalSplineMatchesHandComputedValues) {
  const double times[5] = {0, 1, 2, 3, 4};
  const double bump[5] = {0, 0, 1, 0, 0};
  // By hand: M1 = M3 = 18/7, M2 = -30/7, so S(1.5) = 17/28.
  EXPECT_NEAR(naturalCubicSpline5(times, bump, 1.5), 17.0 / 28.0, 1e-12);
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(naturalCubicSpline5(times, bump, times[i]), bump[i], 1e-12);
  // A natural cubic spline reproduces straight lines exactly, on uneven knots too.
  const double uneven[5] = {-4, -3, 0.5, 4, 5};
  double line[5];
  for (int i = 0; i < 5; ++i)
    line[i] = 2.0 - 0.5 * uneven[i];
  for (double t = -4; t <= 5; t += 0.25)
    EXPECT_NEAR(naturalCubicSpline5(uneven, line, t), 2.0 - 0.5 * t, 1e-12);
}

TEST(GraphWalk, WithoutSmoothingTheStitchedTrackIsThePlainConcatenation) {
  const TwoClips clips = twoClips(0.8);
  auto walk = parseGraphWalk("a:10-99, b:100-159 > a:40-120", clips.graph);
  ASSERT_TRUE(walk.isOk()) << walk.status().describe();
  ASSERT_EQ(walk->connections.size(), 2U);
  EXPECT_EQ(walk->connections[0], (WalkConnection{EdgeKind::Transition, 0.2F}));
  EXPECT_EQ(walk->frameCount(), 90 + 60 + 81);
  const auto tracks = clips.tracks();
  auto stitched = stitchGraphWalk(*walk, clips.graph, tracks, StitchOptions{});
  ASSERT_TRUE(stitched.isOk()) << stitched.status().describe();
  const SkeletonTrack& raw = stitched->raw;
  ASSERT_EQ(raw.frameCount(), 231);
  EXPECT_EQ(raw.jointCount(), 20);
  EXPECT_TRUE(raw.validate().isOk());
  std::int64_t f = 0;
  for (const WalkSegment& segment : walk->segments) {
    const SkeletonTrack& source = segment.clip == 0 ? clips.a : clips.b;
    for (std::int64_t s = segment.firstFrame; s <= segment.lastFrame; ++s, ++f) {
      for (int j = 0; j < 20; ++j)
        ASSERT_EQ(raw.position(f, j), source.position(s, j));
      EXPECT_DOUBLE_EQ(raw.timestamp(f), static_cast<double>(f) / 30.0);
    }
  }
  EXPECT_EQ(stitched->smoothed.allPositions(), raw.allPositions());
  ASSERT_EQ(stitched->seams.size(), 2U);
  EXPECT_EQ(stitched->seams[0].frame, 89);
  EXPECT_EQ(stitched->seams[1].frame, 149);
  EXPECT_EQ(walk->describe(clips.graph), "a:10-99 > b:100-159 > a:40-120");
}

TEST(GraphWalk, SmoothingShrinksAPlantedSeamJump) {
  const TwoClips clips = twoClips(1.6);
  auto walk = parseGraphWalk("a:10-99,b:100-159", clips.graph);
  ASSERT_TRUE(walk.isOk());
  const auto tracks = clips.tracks();
  StitchOptions options;
  options.smoothing.replacedFrames = 4;
  auto stitched = stitchGraphWalk(*walk, clips.graph, tracks, options);
  ASSERT_TRUE(stitched.isOk()) << stitched.status().describe();
  ASSERT_EQ(stitched->seams.size(), 1U);
  EXPECT_EQ(stitched->seams[0].replacedEachSide, 4);
  EXPECT_EQ(stitched->seams[0].jointsSmoothed, 20);
  auto metrics = measureStitchedWalk(*stitched, *walk, FeatureSpec{}, 5);
  ASSERT_TRUE(metrics.isOk()) << metrics.status().describe();
  ASSERT_EQ(metrics->seams.size(), 1U);
  const SeamMetrics& seam = metrics->seams[0];
  // The planted pose change is several steps' worth; the spline spreads it over 9 intervals.
  EXPECT_GT(seam.jumpRaw, 4.0 * metrics->typicalStep);
  EXPECT_LT(seam.jumpSmoothed, 0.35 * seam.jumpRaw);
  EXPECT_LT(metrics->smoothnessSmoothed, metrics->smoothnessRaw);
  // Only frames 86..93 (k - n + 1 .. k + n, k = 89) change.
  for (std::int64_t f = 0; f < stitched->raw.frameCount(); ++f) {
    const bool replaced = f >= 86 && f <= 93;
    const bool same = stitched->smoothed.positions(f)[7] == stitched->raw.positions(f)[7];
    EXPECT_EQ(same, !replaced) << "frame " << f;
  }
  // Bones keep their rest lengths in the raw frames; the position spline bends them slightly.
  const auto& rest = ArticulatedMotion::restOffsets();
  for (const auto& [child, parent] : JointSet::kinectV1().bones()) {
    for (std::int64_t f : {0L, 85L, 94L, 149L}) {
      EXPECT_NEAR(boneLength(stitched->smoothed, f, child, parent),
                  rest[static_cast<std::size_t>(child)].norm(), 1e-5);
    }
  }
  std::printf(
      "seam jump raw %.4f m, smoothed %.4f m, typical step %.4f m, smoothness %.4f -> %.4f, bone "
      "change %.4f m\n",
      seam.jumpRaw, seam.jumpSmoothed, metrics->typicalStep, metrics->smoothnessRaw,
      metrics->smoothnessSmoothed, seam.maxBoneLengthChange);
  EXPECT_GT(seam.maxBoneLengthChange, 0.0);
  EXPECT_LT(seam.maxBoneLengthChange, 0.02);
}

TEST(GraphWalk, SmoothingASeamlessJoinChangesAlmostNothing) {
  // armPhaseOffset 0: a and b are the same motion, so a -> b at the same time is seamless.
  const TwoClips clips = twoClips(0.0);
  auto walk = parseGraphWalk("a:10-99,b:100-159", clips.graph);
  ASSERT_TRUE(walk.isOk());
  StitchOptions options;
  options.smoothing.replacedFrames = 3;
  const auto tracks = clips.tracks();
  auto stitched = stitchGraphWalk(*walk, clips.graph, tracks, options);
  ASSERT_TRUE(stitched.isOk());
  auto metrics = measureStitchedWalk(*stitched, *walk, FeatureSpec{}, 5);
  ASSERT_TRUE(metrics.isOk());
  // The spline through a smooth motion stays within millimetres of it.
  for (std::int64_t f = 87; f <= 92; ++f) {
    for (int j = 0; j < 20; ++j) {
      EXPECT_LT((stitched->smoothed.position(f, j) - stitched->raw.position(f, j)).norm(), 0.01F);
    }
  }
  EXPECT_NEAR(metrics->seams[0].jumpSmoothed, metrics->seams[0].jumpRaw, 0.02);
}

TEST(GraphWalk, ShortSegmentsSmoothLess) {
  // A segment between two seams gives each (length - 2) / 2 frames, so that neither seam's
  // control frames fall inside the other's replaced run: a 6-frame middle segment gives each 2
  // (its frames 2 and 3 are control frames of both seams and stay raw), a 3-frame one none; a
  // 2-frame first segment has no room for two control frames.
  const ArticulatedMotion motion(91);
  const SkeletonTrack a = sampleMotion(motion, "a", 100);
  const SkeletonTrack b = sampleMotion(motion, "b", 100, 0.0, 30.0, 0.0, 7, 1.0);
  const std::vector<GraphConnection> connections = {
      transitionConnection({0, 49, 1, 49, 0.2F}), transitionConnection({1, 52, 0, 52, 0.2F}),
      transitionConnection({1, 55, 0, 55, 0.2F}), transitionConnection({0, 1, 1, 1, 0.2F})};
  auto graph = MotionGraph::build({{"a", 100, 30.0}, {"b", 100, 30.0}}, connections);
  ASSERT_TRUE(graph.isOk());
  const std::vector<const SkeletonTrack*> tracks = {&a, &b};
  StitchOptions options;
  options.smoothing.replacedFrames = 5;

  auto six = parseGraphWalk("a:30-49,b:50-55,a:56-80", *graph);
  ASSERT_TRUE(six.isOk()) << six.status().describe();
  auto stitchedSix = stitchGraphWalk(*six, *graph, tracks, options);
  ASSERT_TRUE(stitchedSix.isOk());
  ASSERT_EQ(stitchedSix->seams.size(), 2U);
  EXPECT_EQ(stitchedSix->seams[0].replacedEachSide, 2);
  EXPECT_EQ(stitchedSix->seams[1].replacedEachSide, 2);
  for (const std::int64_t control : {22, 23}) {
    const auto smoothed = stitchedSix->smoothed.positions(control);
    const auto raw = stitchedSix->raw.positions(control);
    EXPECT_TRUE(std::equal(smoothed.begin(), smoothed.end(), raw.begin()))
        << "frame " << control << " is a control frame of both seams";
  }

  auto three = parseGraphWalk("a:30-49,b:50-52,a:53-80", *graph);
  ASSERT_TRUE(three.isOk()) << three.status().describe();
  auto stitchedThree = stitchGraphWalk(*three, *graph, tracks, options);
  ASSERT_TRUE(stitchedThree.isOk());
  ASSERT_EQ(stitchedThree->seams.size(), 2U);
  EXPECT_EQ(stitchedThree->seams[0].replacedEachSide, 0);
  EXPECT_EQ(stitchedThree->seams[1].replacedEachSide, 0);

  auto early = parseGraphWalk("a:0-1,b:2-60", *graph);
  ASSERT_TRUE(early.isOk()) << early.status().describe();
  auto stitchedEarly = stitchGraphWalk(*early, *graph, tracks, options);
  ASSERT_TRUE(stitchedEarly.isOk());
  EXPECT_EQ(stitchedEarly->seams[0].replacedEachSide, 0);
  EXPECT_EQ(stitchedEarly->smoothed.allPositions(), stitchedEarly->raw.allPositions());
}

TEST(ConnectionSmoothing, JointsUntrackedInAControlFrameKeepTheirRawPositions) {
  const ArticulatedMotion motion(95);
  SkeletonTrack track = sampleMotion(motion, "t", 60);
  // Seam after frame 29, n = 3: control frames 25, 26, 29, 30, 33, 34. The head is lost in 25.
  const int head = *JointSet::kinectV1().indexOf(Anatomy::Head);
  track.states(25)[static_cast<std::size_t>(head)] = TrackingState::NotTracked;
  const SkeletonTrack raw = track;
  const std::vector<std::int64_t> seams = {29};
  auto applied = smoothConnections(track, seams, {.replacedFrames = 3});
  ASSERT_TRUE(applied.isOk());
  EXPECT_EQ(applied->front(), (SeamSmoothing{29, 3, 19}));
  for (std::int64_t f = 27; f <= 32; ++f)
    EXPECT_EQ(track.position(f, head), raw.position(f, head));
  // Nothing tracked at a control frame: nothing replaced, and it says so.
  for (auto& state : track.states(26))
    state = TrackingState::NotTracked;
  auto none = smoothConnections(track, seams, {.replacedFrames = 3});
  ASSERT_TRUE(none.isOk());
  EXPECT_EQ(none->front(), (SeamSmoothing{29, 0, 0}));
  // Seams out of order or outside the track are refused.
  const std::vector<std::int64_t> unordered = {30, 20};
  EXPECT_EQ(smoothConnections(track, unordered, {}).status().code(), StatusCode::InvalidArgument);
  const std::vector<std::int64_t> outside = {59};
  EXPECT_EQ(smoothConnections(track, outside, {}).status().code(), StatusCode::InvalidArgument);
}

TEST(GraphWalk, WalkSpecsMustFollowGraphEdges) {
  const TwoClips clips = twoClips(0.5);
  const auto refuse = [&](const std::string& spec, const std::string& fragment) {
    auto walk = parseGraphWalk(spec, clips.graph);
    ASSERT_FALSE(walk.isOk()) << spec;
    EXPECT_EQ(walk.status().code(), StatusCode::InvalidArgument);
    EXPECT_NE(walk.status().message().find(fragment), std::string::npos) << walk.status().message();
  };
  refuse("a:10-98,b:100-150", "no graph edge");
  refuse("a:10-99,b:101-150", "no graph edge");
  refuse("c:10-99", "no clip of that name");
  refuse("a:ten-99", "not integers");
  refuse("a:10", "not clip:first-last");
  refuse("a:10-250", "not a frame range");
  refuse("a:50-20", "not a frame range");
  refuse("", "no segments");
  // Clip indices work as names; contiguous segments of one clip are plain playback.
  auto byIndex = parseGraphWalk("0:10-50,0:51-99,1:100-120", clips.graph);
  ASSERT_TRUE(byIndex.isOk()) << byIndex.status().describe();
  EXPECT_EQ(byIndex->connections[0].kind, EdgeKind::Continuation);
  EXPECT_EQ(byIndex->connections[1].kind, EdgeKind::Transition);

  // After pruning, frames outside the kept component are not part of the graph.
  const MotionGraph kept = clips.graph.largestStronglyConnectedComponent();
  auto pruned = parseGraphWalk("a:0-99,b:100-159", kept);
  ASSERT_FALSE(pruned.isOk());
  EXPECT_NE(pruned.status().message().find("not in the graph"), std::string::npos);
  EXPECT_TRUE(parseGraphWalk("a:40-99,b:100-159,a:40-99", kept).isOk());
}

TEST(GraphWalk, RandomWalksAreSeededAndFollowTheGraph) {
  const TwoClips clips = twoClips(0.5);
  const MotionGraph kept = clips.graph.largestStronglyConnectedComponent();
  RandomWalkOptions options;
  options.segments = 6;
  options.seed = 42;
  auto first = randomGraphWalk(kept, options);
  auto second = randomGraphWalk(kept, options);
  ASSERT_TRUE(first.isOk() && second.isOk());
  EXPECT_EQ(first->segments, second->segments);
  ASSERT_EQ(first->segments.size(), 6U);  // a pruned graph never dead-ends
  GraphWalk copy = *first;
  ASSERT_TRUE(resolveGraphWalk(copy, kept).isOk());
  EXPECT_EQ(copy.connections, first->connections);
  for (const WalkConnection& c : first->connections)
    EXPECT_NE(c.kind, EdgeKind::Continuation);

  options.seed = 43;
  bool differs = false;
  for (std::uint64_t seed = 43; seed < 53 && !differs; ++seed) {
    options.seed = seed;
    differs = randomGraphWalk(kept, options)->segments != first->segments;
  }
  EXPECT_TRUE(differs);

  EXPECT_EQ(randomGraphWalk(MotionGraph{}, options).status().code(), StatusCode::InvalidArgument);
  options.segments = 0;
  EXPECT_EQ(randomGraphWalk(kept, options).status().code(), StatusCode::InvalidArgument);
  options.segments = 2;
  options.startNode = 99;
  EXPECT_EQ(randomGraphWalk(kept, options).status().code(), StatusCode::InvalidArgument);
}

TEST(GraphWalk, StitchingRefusesMismatchedClips) {
  const TwoClips clips = twoClips(0.5);
  auto walk = parseGraphWalk("a:10-99,b:100-159", clips.graph);
  ASSERT_TRUE(walk.isOk());
  // b on another skeleton.
  SkeletonTrack bV2 =
      SkeletonTrack::zeros("b", TrackRole::Sensor, sharedJointSet(JointSet::kinectV2()), 200, 30.0);
  const std::vector<const SkeletonTrack*> mixed = {&clips.a, &bV2};
  auto refused = stitchGraphWalk(*walk, clips.graph, mixed, StitchOptions{});
  ASSERT_FALSE(refused.isOk());
  EXPECT_NE(refused.status().message().find("joint set"), std::string::npos);
  // A track that is not the graph's clip.
  const SkeletonTrack shortB = test::sliceTrack(clips.b, "b", 0, 150);
  const std::vector<const SkeletonTrack*> wrongLength = {&clips.a, &shortB};
  EXPECT_FALSE(stitchGraphWalk(*walk, clips.graph, wrongLength, StitchOptions{}).isOk());
  // Different frame rates.
  auto graph25 =
      MotionGraph::build({{"a", 200, 30.0}, {"b", 200, 25.0}},
                         std::vector<GraphConnection>{transitionConnection({0, 99, 1, 99, 0.2F})});
  ASSERT_TRUE(graph25.isOk());
  auto walk25 = parseGraphWalk("a:10-99,b:100-159", *graph25);
  ASSERT_TRUE(walk25.isOk());
  const auto tracks = clips.tracks();
  auto rate = stitchGraphWalk(*walk25, *graph25, tracks, StitchOptions{});
  ASSERT_FALSE(rate.isOk());
  EXPECT_NE(rate.status().message().find("frame rate"), std::string::npos);
  // Negative smoothing.
  StitchOptions negative;
  negative.smoothing.replacedFrames = -1;
  EXPECT_EQ(stitchGraphWalk(*walk, clips.graph, tracks, negative).status().code(),
            StatusCode::InvalidArgument);
  // Too short for one DistMotion(t, t + 1).
  auto tiny = parseGraphWalk("a:95-99,b:100-104", clips.graph);
  ASSERT_TRUE(tiny.isOk());
  auto tinyTrack = stitchGraphWalk(*tiny, clips.graph, tracks, StitchOptions{});
  ASSERT_TRUE(tinyTrack.isOk());
  auto tinyMetrics = measureStitchedWalk(*tinyTrack, *tiny, FeatureSpec{}, 5);
  ASSERT_FALSE(tinyMetrics.isOk());
  EXPECT_NE(tinyMetrics.status().message().find("2N + 1 = 11"), std::string::npos);
}

TEST(GraphWalk, EndToEndFromTransitionSearchToSmoothedWalk) {
  // Take b holds the second half of take a's motion, then the first half (with its own sensor
  // jitter): the search must find where they line up, the pruned graph cycles between them,
  // and a random walk through it stitches with seam jumps no larger than ordinary motion.
  const ArticulatedMotion motion(101);
  const SkeletonTrack a = sampleMotion(motion, "a", 240, 0.0, 30.0, 0.002, 1);
  const SkeletonTrack secondHalf = sampleMotion(motion, "b1", 140, 100.0, 30.0, 0.002, 2);
  const SkeletonTrack firstHalf = sampleMotion(motion, "b2", 100, 0.0, 30.0, 0.002, 3);
  SkeletonTrack b("b", TrackRole::Sensor, a.jointSetPtr());
  for (const SkeletonTrack* half : {&secondHalf, &firstHalf}) {
    for (std::int64_t f = 0; f < half->frameCount(); ++f) {
      b.appendFrame(static_cast<double>(b.frameCount()) / 30.0, half->positions(f), half->states(f),
                    half->confidences(f));
    }
  }
  std::vector<PoseFeatures> features;
  features.push_back(*PoseFeatures::extract(a, FeatureSpec{}));
  features.push_back(*PoseFeatures::extract(b, FeatureSpec{}));
  TransitionOptions options;
  options.mode = TransitionMode::AllLocalMinima;
  options.neighbourhoodRadius = 10;
  options.threshold = 0.15;  // true matches only: 2 mm jitter gives a few centimetres
  auto edges = findTransitionEdges(features, options);
  ASSERT_TRUE(edges.isOk()) << edges.status().describe();
  ASSERT_GE(edges->size(), 4U);
  std::vector<GraphConnection> connections;
  for (const TransitionEdge& e : *edges)
    connections.push_back(transitionConnection(e));
  auto graph = MotionGraph::build({{"a", 240, 30.0}, {"b", 240, 30.0}}, connections);
  ASSERT_TRUE(graph.isOk()) << graph.status().describe();
  const MotionGraph kept = graph->largestStronglyConnectedComponent();
  ASSERT_FALSE(kept.empty());
  RandomWalkOptions walkOptions;
  walkOptions.segments = 5;
  auto walk = randomGraphWalk(kept, walkOptions);
  ASSERT_TRUE(walk.isOk());
  const std::vector<const SkeletonTrack*> tracks = {&a, &b};
  StitchOptions stitch;
  stitch.smoothing.replacedFrames = 3;
  auto stitched = stitchGraphWalk(*walk, kept, tracks, stitch);
  ASSERT_TRUE(stitched.isOk()) << stitched.status().describe();
  auto metrics = measureStitchedWalk(*stitched, *walk, FeatureSpec{}, 5);
  ASSERT_TRUE(metrics.isOk()) << metrics.status().describe();
  ASSERT_FALSE(metrics->seams.empty());
  for (const SeamMetrics& seam : metrics->seams) {
    EXPECT_LT(seam.jumpRaw, 2.5 * metrics->typicalStep);
    EXPECT_LT(seam.edgeCost, 0.15F);
  }
}

}  // namespace
}  // namespace segue
