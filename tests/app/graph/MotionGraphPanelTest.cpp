// The motion-graph view and the graph player: the graph on screen is the one core builds for the
// same parameters, a threshold change rebuilds it, hovering and clicking an edge read it out,
// select it, mark its frame pair in the similarity heatmap and announce it, and the player
// takes a picked edge at its branch point (and the default one without a pick).
#include <gtest/gtest.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMouseEvent>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTest>
#include <QToolButton>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "AppTestSupport.h"
#include "CliRun.h"
#include "MainWindow.h"
#include "PythonNumpy.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "capture/TimelinePanel.h"
#include "graph/GraphPlayerView.h"
#include "graph/MotionGraphPanel.h"
#include "graph/MotionGraphView.h"
#include "graph/WalkTimeline.h"
#include "segue/analysis/MotionGraphExport.h"
#include "segue/analysis/PoseFeatures.h"
#include "segue/cloud/PointCloudFile.h"
#include "segue/session/ParameterKeys.h"
#include "segue/session/Session.h"
#include "session/ParametersPanel.h"
#include "similarity/HeatmapWidget.h"
#include "similarity/SimilarityPanel.h"

namespace segue::app {
namespace {

using test::waitUntil;

class MotionGraphPanelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Several repetitions of each motion, so that each clip has a self-loop.
    auto written = test::cachedSyntheticSession(
        "motion-graph",
        {{.motion = "swinging_arms", .seconds = 5.0, .seed = 11},
         {.motion = "spreading_arms_knees_bent", .seconds = 7.0, .seed = 12, .colour = true}});
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    sessionFile_ = *written;
  }

  void SetUp() override {
    window_ = test::makeTestWindow();
    ASSERT_TRUE(test::openAndSettle(*window_, sessionFile_, 2,
                                    [this] { return panel().result() != nullptr; }));
    ASSERT_TRUE(panel().result()->status.isOk()) << panel().result()->status.describe();
  }

  MotionGraphPanel& panel() { return window_->motionGraph(); }
  const MotionGraph& shownGraph() { return panel().result()->graph; }

  // The graph straight from the analysis library: a self-loop per clip (where one exists) and
  // the paper's best transition per ordered clip pair, at the parameters given.
  MotionGraph coreGraph(double transitionThreshold) {
    const PipelineParameters& p = window_->parameters();
    std::vector<PoseFeatures> features;
    std::vector<MotionGraphClip> clips;
    for (int c = 0; c < 2; ++c) {
      const auto capture = window_->session().capture(c);
      const SkeletonTrack* track = capture->track(TrackRole::Sensor);
      Result<PoseFeatures> extracted = PoseFeatures::extract(*track, FeatureSpec{});
      EXPECT_TRUE(extracted.isOk()) << extracted.status().describe();
      features.push_back(std::move(extracted).value());
      clips.push_back({capture->name(), track->frameCount(), capture->fps()});
    }
    std::vector<GraphConnection> connections;
    SelfLoopOptions loops;
    loops.window = p.intValue(QStringLiteral("similarity.window"));
    loops.threshold = p.value(QStringLiteral("selfloop.threshold"));
    loops.minLoopSeconds = p.value(QStringLiteral("selfloop.minLoopSeconds"));
    for (int c = 0; c < 2; ++c) {
      const Result<SelfLoop> loop = detectSelfLoop(features[static_cast<std::size_t>(c)],
                                                   clips[static_cast<std::size_t>(c)].fps, loops);
      if (loop) connections.push_back(selfLoopConnection(c, loop->to, loop->from, loop->cost));
    }
    TransitionOptions transitions;
    transitions.window = loops.window;
    transitions.threshold = transitionThreshold;
    const Result<std::vector<TransitionEdge>> edges = findTransitionEdges(features, transitions);
    EXPECT_TRUE(edges.isOk()) << edges.status().describe();
    if (edges) {
      for (const TransitionEdge& edge : *edges)
        connections.push_back(transitionConnection(edge));
    }
    Result<MotionGraph> built = MotionGraph::build(clips, connections);
    EXPECT_TRUE(built.isOk()) << built.status().describe();
    return built.isOk() ? std::move(built).value() : MotionGraph();
  }

  void waitForRecompute() {
    ASSERT_TRUE(waitUntil([this] { return window_->settled(); }, 120000));
  }

  // The first edge of a kind in the graph shown (-1 when there is none).
  int firstEdge(EdgeKind kind) {
    const auto& edges = shownGraph().edges();
    const auto found = std::find_if(edges.begin(), edges.end(),
                                    [kind](const GraphEdge& edge) { return edge.kind == kind; });
    return found == edges.end() ? -1 : static_cast<int>(found - edges.begin());
  }

  void focusPanel() {
    window_->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(window_.get()));
    panel().setFocus();
    QApplication::processEvents();
  }

  // Plays through the graph's first transition and `framesAfter` frames past it (Right key);
  // returns the edge, or -1 when the graph has none.
  int playPastFirstTransition(int framesAfter) {
    const int e = firstEdge(EdgeKind::Transition);
    if (e < 0) return -1;
    focusPanel();
    playThrough(e, true);
    for (int k = 0; k < framesAfter; ++k)
      QTest::keyClick(&panel(), Qt::Key_Right);
    return e;
  }

  // Plays (with the Right key) from a few frames before `edge` leaves its node, picking it
  // with its number key when `pick`, until the jump; returns the position after it.
  PlayerPosition playThrough(int e, bool pick) {
    GraphPlayer& player = panel().player();
    const GraphEdge& edge = shownGraph().edges()[static_cast<std::size_t>(e)];
    const GraphNode& node = shownGraph().nodes()[static_cast<std::size_t>(edge.source)];
    EXPECT_TRUE(player.seek(edge.sourceClip, std::max(node.firstFrame, edge.sourceFrame - 10)));
    const std::optional<UpcomingBranch> branch = player.upcomingBranch(player.lookAheadFrames());
    EXPECT_TRUE(branch.has_value());
    if (!branch) return {};
    EXPECT_EQ(branch->node, edge.source);
    const auto at = std::find(branch->candidates.begin(), branch->candidates.end(), e);
    EXPECT_NE(at, branch->candidates.end());
    // Each candidate is shown as a ghost of the pose it leads to.
    EXPECT_EQ(panel().playerView().ghostCount(), static_cast<int>(branch->candidates.size()));
    if (pick) {
      const int key = static_cast<int>(at - branch->candidates.begin()) + 1;
      QTest::keyClick(&panel(), static_cast<Qt::Key>(Qt::Key_0 + key));
      EXPECT_EQ(player.pickedEdge(), std::optional<int>(e));
      const GhostPose& ghost = panel().playerView().ghosts()[static_cast<std::size_t>(key - 1)];
      EXPECT_TRUE(ghost.picked);
      EXPECT_EQ(ghost.clip, edge.targetClip);
      EXPECT_EQ(ghost.frame, edge.targetFrame + 1);
    }
    for (std::int64_t k = 0; k <= branch->framesAway; ++k)
      QTest::keyClick(&panel(), Qt::Key_Right);
    return player.position();
  }

  static std::filesystem::path sessionFile_;
  std::unique_ptr<MainWindow> window_;
};

std::filesystem::path MotionGraphPanelTest::sessionFile_;

TEST_F(MotionGraphPanelTest, ShowsTheGraphTheCoreBuildsForTheSameParameters) {
  const MotionGraph expected =
      coreGraph(window_->parameters().value(QStringLiteral("transition.threshold")));
  const MotionGraph& shown = shownGraph();
  EXPECT_EQ(shown.nodes(), expected.nodes());
  EXPECT_EQ(shown.edges(), expected.edges());
  // Both clips repeat their motion: each has its self-loop, and the clips reach each other.
  EXPECT_EQ(shown.edgeCount(EdgeKind::SelfLoop), 2);
  EXPECT_GE(shown.edgeCount(EdgeKind::Transition), 1);
  EXPECT_GT(shown.nodeCount(), 2);
  MotionGraphView& view = panel().view();
  EXPECT_EQ(view.drawnNodeCount(), expected.nodeCount());
  EXPECT_EQ(view.drawnEdgeCount(), expected.edgeCount());
  const QString summary = panel().findChild<QLabel*>(QStringLiteral("summary"))->text();
  const GraphConnectivity reach = connectivityOf(expected);
  EXPECT_TRUE(summary.startsWith(
      QStringLiteral("%1 % of frames reachable; ").arg(100.0 * reach.frameShare(), 0, 'f', 0)))
      << summary.toStdString();
  EXPECT_TRUE(summary.contains(QStringLiteral("%1 nodes, %2 edges (2 self-loops, %3 transitions")
                                   .arg(expected.nodeCount())
                                   .arg(expected.edgeCount())
                                   .arg(expected.edgeCount(EdgeKind::Transition))))
      << summary.toStdString();
  EXPECT_EQ(panel().result()->connectivity.sccFrames, reach.sccFrames);
}

// What `segue graph` writes for a session file, read back (every node kept, the sensor track,
// as the panel shows it).
MotionGraph cliGraph(const std::filesystem::path& session, const test::ScratchDir& scratch) {
  const auto out = scratch / "cli-graph.json";
  const test::CliRunResult run =
      test::runSegue("graph " + test::shellQuoted(session) +
                         " --track sensor --no-prune -q --out " + test::shellQuoted(out),
                     scratch.path());
  EXPECT_EQ(run.exitCode, 0) << run.err;
  Result<MotionGraph> read = readMotionGraphJson(out);
  EXPECT_TRUE(read.isOk()) << read.status().describe();
  return read.isOk() ? std::move(read).value() : MotionGraph();
}

void expectSameGraph(const MotionGraph& shown, const MotionGraph& cli) {
  ASSERT_EQ(shown.nodes(), cli.nodes());
  ASSERT_EQ(shown.edges().size(), cli.edges().size());
  for (std::size_t e = 0; e < cli.edges().size(); ++e) {
    const GraphEdge& a = shown.edges()[e];
    const GraphEdge& b = cli.edges()[e];
    EXPECT_EQ(a.kind, b.kind) << "edge " << e;
    EXPECT_EQ(
        std::tie(a.source, a.target, a.sourceClip, a.sourceFrame, a.targetClip, a.targetFrame),
        std::tie(b.source, b.target, b.sourceClip, b.sourceFrame, b.targetClip, b.targetFrame))
        << "edge " << e;
    EXPECT_NEAR(a.cost, b.cost, 1e-6) << "edge " << e;  // JSON holds the cost in decimal
  }
}

// One truth: the workbench and the command line build the same graph of the same session file,
// with its parameters unsaid (the defaults) and with some saved (a threshold and the paper's
// self-loop rule, which has no control of its own in the workbench).
TEST_F(MotionGraphPanelTest, BuildsTheGraphSegueGraphBuildsFromTheSameSessionFile) {
  test::ScratchDir scratch("app-graph-vs-cli");
  EXPECT_DOUBLE_EQ(window_->parameters().value(QStringLiteral("transition.threshold")),
                   TransitionOptions{}.threshold);
  expectSameGraph(shownGraph(), cliGraph(sessionFile_, scratch));

  Result<Session> session = readSession(sessionFile_);
  ASSERT_TRUE(session.isOk()) << session.status().describe();
  session->parameters().set(parameter_keys::kSelfLoopRule, std::string("paper"));
  session->parameters().set(parameter_keys::kTransitionThreshold, 0.4);
  const auto saved = scratch / "saved.segue.json";
  ASSERT_TRUE(writeSession(*session, saved).isOk());
  ASSERT_TRUE(test::openAndSettle(*window_, saved, 2, [this] {
    return panel().result() != nullptr &&
           window_->parameters().selfLoopRule() == SelfLoopRule::Paper;
  }));
  waitForRecompute();
  const QString details = panel().findChild<QLabel*>(QStringLiteral("summary"))->toolTip();
  EXPECT_TRUE(details.contains(QStringLiteral("paper loop rule"))) << details.toStdString();
  expectSameGraph(shownGraph(), cliGraph(saved, scratch));
}

TEST_F(MotionGraphPanelTest, CoverageModeAddsMinimaUntilNinetyPercentOfTheFramesAreReachable) {
  const GraphConnectivity paper = connectivityOf(shownGraph());
  QComboBox* mode = nullptr;
  for (QComboBox* box : panel().findChildren<QComboBox*>()) {
    if (box->findText(QStringLiteral("Coverage 90 %")) >= 0) mode = box;
  }
  ASSERT_NE(mode, nullptr);
  const std::uint64_t runs = panel().job().generation();
  mode->setCurrentIndex(mode->findText(QStringLiteral("Coverage 90 %")));
  waitForRecompute();
  EXPECT_EQ(panel().job().generation(), runs + 1);
  const GraphConnectivity covered = panel().result()->connectivity;
  EXPECT_GE(covered.sccFrames, paper.sccFrames);
  // Either 90 % is reached, or every minimum below the threshold is in and the summary says so.
  const QString tip = panel().findChild<QLabel*>(QStringLiteral("summary"))->toolTip();
  if (panel().result()->coverageReached) {
    EXPECT_GE(covered.frameShare(), 0.9);
  } else {
    EXPECT_TRUE(tip.contains(QStringLiteral("coverage target not reached"))) << tip.toStdString();
  }
  EXPECT_EQ(std::get<std::string>(shownGraph().parameters().at("transition_mode")), "coverage");
  EXPECT_TRUE(tip.contains(QStringLiteral("largest strongly connected component")))
      << tip.toStdString();
}

TEST_F(MotionGraphPanelTest, LoweringTheTransitionThresholdRebuildsTheGraphWithFewerEdges) {
  const MotionGraph& before = shownGraph();
  float cheapest = std::numeric_limits<float>::infinity();
  for (const GraphEdge& edge : before.edges()) {
    if (edge.kind == EdgeKind::Transition) cheapest = std::min(cheapest, edge.cost);
  }
  ASSERT_TRUE(std::isfinite(cheapest));
  const int transitionsBefore = before.edgeCount(EdgeKind::Transition);
  // Just under the cheapest transition: that one (at least) no longer qualifies.
  const double threshold = std::floor(cheapest * 100.0) / 100.0 - 0.01;
  ASSERT_GE(threshold, 0.01);
  const std::uint64_t runs = panel().job().generation();
  window_->parametersPanel().spinBox(QStringLiteral("transition.threshold"))->setValue(threshold);
  waitForRecompute();
  EXPECT_EQ(panel().job().generation(), runs + 1);
  const MotionGraph expected = coreGraph(threshold);
  const MotionGraph& after = shownGraph();
  EXPECT_LT(after.edgeCount(EdgeKind::Transition), transitionsBefore);
  EXPECT_EQ(after.edgeCount(EdgeKind::Transition), expected.edgeCount(EdgeKind::Transition));
  EXPECT_EQ(after.edges(), expected.edges());
  EXPECT_EQ(panel().view().drawnEdgeCount(), expected.edgeCount());
  EXPECT_EQ(after.parameters().at("threshold"), GraphParameter(threshold));
}

TEST_F(MotionGraphPanelTest, ClickingAnEdgeSelectsItAnnouncesItAndMarksItInTheHeatmap) {
  const int e = firstEdge(EdgeKind::Transition);
  ASSERT_GE(e, 0);
  const GraphEdge edge = shownGraph().edges()[static_cast<std::size_t>(e)];
  MotionGraphView& view = panel().view();
  const QPoint at = view.edgeAnchor(e).toPoint();
  ASSERT_EQ(view.edgeAt(at), std::optional<int>(e));

  QMouseEvent move(QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(&view, &move);
  EXPECT_EQ(view.hoveredEdge(), e);
  const QString readout = panel().findChild<QLabel*>(QStringLiteral("readout"))->text();
  const QString expected = QStringLiteral("transition: %1 frame %2 to %3 frame %4, DistMotion %5")
                               .arg(window_->session().captureName(edge.sourceClip))
                               .arg(edge.sourceFrame)
                               .arg(window_->session().captureName(edge.targetClip))
                               .arg(edge.targetFrame)
                               .arg(edge.cost, 0, 'f', 3);
  EXPECT_EQ(readout, expected);

  QSignalSpy announced(&panel(), &MotionGraphPanel::connectionSelected);
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, at);
  EXPECT_EQ(panel().selectedEdge(), e);
  ASSERT_EQ(announced.count(), 1);
  const QList<QVariant> args = announced.front();
  EXPECT_EQ(args[0].toInt(), edge.sourceClip);
  EXPECT_EQ(args[1].toLongLong(), edge.sourceFrame);
  EXPECT_EQ(args[2].toInt(), edge.targetClip);
  EXPECT_EQ(args[3].toLongLong(), edge.targetFrame);
  // The heatmap switches to the edge's clip pair and marks its frame pair.
  waitForRecompute();
  SimilarityPanel& similarity = window_->similarity();
  EXPECT_EQ(similarity.clipA(), edge.sourceClip);
  EXPECT_EQ(similarity.clipB(), edge.targetClip);
  const auto cell = similarity.heatmap().selection();
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ(*cell, (std::pair<std::int64_t, std::int64_t>{edge.sourceFrame, edge.targetFrame}));
  EXPECT_NEAR(similarity.heatmap().valueAt(edge.sourceFrame, edge.targetFrame), edge.cost, 1e-4);
  // And the two matched frames are in the capture views.
  EXPECT_EQ(window_->session().primary(),
            (FrameRef{.capture = edge.sourceClip, .frame = edge.sourceFrame}));
  EXPECT_EQ(window_->session().secondary(),
            (FrameRef{.capture = edge.targetClip, .frame = edge.targetFrame}));
}

TEST_F(MotionGraphPanelTest, PlayerTakesThePickedTransitionAtItsBranchPoint) {
  const int e = firstEdge(EdgeKind::Transition);
  ASSERT_GE(e, 0);
  const GraphEdge edge = shownGraph().edges()[static_cast<std::size_t>(e)];
  ASSERT_NE(panel().player().defaultEdge(edge.source), e) << "a pick must change the walk";
  focusPanel();
  QSignalSpy jumped(&panel().player(), &GraphPlayer::jumped);
  const PlayerPosition after = playThrough(e, true);
  // After source frame s the walk plays on from target frame t + 1 (s and t match).
  EXPECT_EQ(after,
            (PlayerPosition{
                .node = edge.target, .clip = edge.targetClip, .frame = edge.targetFrame + 1}));
  ASSERT_EQ(jumped.count(), 1);
  EXPECT_EQ(jumped.front()[0].toInt(), e);
  EXPECT_FALSE(panel().player().pickedEdge().has_value());
  // The main capture view followed the player.
  EXPECT_EQ(window_->session().primary(),
            (FrameRef{.capture = edge.targetClip, .frame = edge.targetFrame + 1}));
  const GraphWalk& walk = panel().player().walk();
  ASSERT_EQ(walk.segments.size(), 2U);
  EXPECT_EQ(walk.segments[0].lastFrame, edge.sourceFrame);
  EXPECT_EQ(walk.connections[0].kind, EdgeKind::Transition);
  // The player's camera followed the figure across the jump and kept all of it in view.
  EXPECT_GT(panel().playerView().figureViewExtent(), 0.1);
  EXPECT_LE(panel().playerView().figureViewExtent(), 0.9 + 1e-3);
}

TEST_F(MotionGraphPanelTest, WithoutAPickThePlayerKeepsToTheSelfLoop) {
  const int e = firstEdge(EdgeKind::SelfLoop);
  ASSERT_GE(e, 0);
  const GraphEdge edge = shownGraph().edges()[static_cast<std::size_t>(e)];
  ASSERT_EQ(panel().player().defaultEdge(edge.source), e);
  focusPanel();
  const PlayerPosition after = playThrough(e, false);
  EXPECT_EQ(after,
            (PlayerPosition{
                .node = edge.target, .clip = edge.sourceClip, .frame = edge.targetFrame + 1}));
}

TEST_F(MotionGraphPanelTest, ThePlayerShowsThePersonsCloudPosedOntoTheSmoothedPoseAtSeams) {
  GraphPlayerView& view = panel().playerView();
  panel().setPlayerShows(PlayerShows::CloudDepth);
  ASSERT_TRUE(waitUntil([&] { return !panel().cloudJob().running() && view.cloudPointCount() > 0; },
                        120000));
  EXPECT_GT(view.cloudPointCount(), 100);
  const int e = firstEdge(EdgeKind::SelfLoop);
  ASSERT_GE(e, 0);
  const GraphEdge edge = shownGraph().edges()[static_cast<std::size_t>(e)];
  const int n = window_->parameters().intValue(QString::fromLatin1(parameter_keys::kSmoothFrames));
  ASSERT_GT(n, 0);
  GraphPlayer& player = panel().player();
  ASSERT_TRUE(player.seek(edge.sourceClip, edge.sourceFrame - n - 3));
  focusPanel();
  // Frames before the smoothed run are shown as captured; inside it, posed.
  std::vector<bool> posed;
  for (int k = 0; k < 2 * n + 6; ++k) {
    posed.push_back(view.cloudPosed());
    EXPECT_GT(view.cloudPointCount(), 100) << "step " << k;
    QTest::keyClick(&panel(), Qt::Key_Right);
  }
  // Step k shows frame sourceFrame - n - 3 + k: steps 0-3 lie before the run (its first frame
  // is sourceFrame - n + 1), steps 4 .. 2n + 3 in it (n before the seam, n after).
  for (int k = 0; k < 2 * n + 6; ++k) {
    const bool inRun = k >= 4 && k < 4 + 2 * n;
    EXPECT_EQ(posed[static_cast<std::size_t>(k)], inRun) << "step " << k;
  }
  EXPECT_EQ(player.walk().connections.size(), 1U);
  if (const char* folder = std::getenv("SEGUE_TEST_GRABS")) {
    panel().grab().save(QString::fromLocal8Bit(folder) + QStringLiteral("/player-cloud.png"));
  }
  // Bone colours show the binding; the skeleton view hides the cloud.
  panel().setPlayerShows(PlayerShows::CloudBones);
  EXPECT_GT(view.cloudPointCount(), 100);
  panel().setPlayerShows(PlayerShows::Skeleton);
  EXPECT_EQ(view.cloudPointCount(), 0);
}

TEST_F(MotionGraphPanelTest, SpaceAndTheNumberKeysBelongToThePlayerWhileThePanelHasFocus) {
  focusPanel();
  QTest::keyClick(&panel(), Qt::Key_Space);
  EXPECT_TRUE(panel().player().playing());
  EXPECT_FALSE(window_->timeline().playing());
  const PlayerPosition start = panel().player().position();
  ASSERT_TRUE(waitUntil([&] { return panel().player().position() != start; }, 5000));
  QTest::keyClick(&panel(), Qt::Key_Space);
  EXPECT_FALSE(panel().player().playing());
  // A number beyond the candidates picks nothing.
  QTest::keyClick(&panel(), Qt::Key_9);
  EXPECT_FALSE(panel().player().pickedEdge().has_value());
}

TEST_F(MotionGraphPanelTest, ClickingANodeBarPlaysFromThatFrame) {
  const GraphNode& node = shownGraph().nodes().back();
  const std::int64_t frame = (node.firstFrame + node.lastFrame) / 2;
  MotionGraphView& view = panel().view();
  const QPoint at = view.framePosition(node.clip, frame).toPoint();
  ASSERT_EQ(view.nodeAt(at), std::optional<int>(shownGraph().nodeCount() - 1));
  QMouseEvent move(QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(&view, &move);
  const QString readout = panel().findChild<QLabel*>(QStringLiteral("readout"))->text();
  EXPECT_TRUE(readout.startsWith(QStringLiteral("node %1: %2 frames %3-%4")
                                     .arg(shownGraph().nodeCount() - 1)
                                     .arg(window_->session().captureName(node.clip))
                                     .arg(node.firstFrame)
                                     .arg(node.lastFrame)))
      << readout.toStdString();
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, at);
  const PlayerPosition& position = panel().player().position();
  EXPECT_EQ(position.node, shownGraph().nodeCount() - 1);
  EXPECT_EQ(position.clip, node.clip);
  // Within a frame of the one aimed at (pixels are coarser than frames on a wide clip).
  EXPECT_LE(std::abs(position.frame - frame), 1);
  // The player's view shows that frame's skeleton: every joint the sensor reported.
  const auto states =
      window_->session().capture(node.clip)->track(TrackRole::Sensor)->states(position.frame);
  EXPECT_EQ(panel().playerView().poseJointCount(),
            std::count_if(states.begin(), states.end(),
                          [](TrackingState s) { return s != TrackingState::NotTracked; }));
}

// A long capture's loops are a few pixels wide at the fitted scale: the time axis zooms about
// the pointer, pans by dragging empty space, and 0 fits it again; labels never cover captions.
TEST_F(MotionGraphPanelTest, TheTimeAxisZoomsAboutThePointerPansByDragAndZeroFitsIt) {
  MotionGraphView& view = panel().view();
  // The node drawn nearest the middle of the view: room to zoom about it and pan either way.
  const auto& nodes = shownGraph().nodes();
  const GraphNode& node = *std::min_element(
      nodes.begin(), nodes.end(), [&view](const GraphNode& a, const GraphNode& b) {
        const auto middleOf = [&view](const GraphNode& n) {
          return std::abs(view.framePosition(n.clip, (n.firstFrame + n.lastFrame) / 2).x() -
                          0.5 * view.width());
        };
        return middleOf(a) < middleOf(b);
      });
  const std::int64_t frame = (node.firstFrame + node.lastFrame) / 2;
  const QPointF fitted = view.framePosition(node.clip, frame);
  const double fittedStep = view.framePosition(node.clip, frame + 10).x() - fitted.x();
  ASSERT_GT(fittedStep, 0.0);

  // Two wheel notches up at that frame: x1.15 each, the frame stays under the pointer.
  for (int notch = 0; notch < 2; ++notch) {
    QWheelEvent wheel(fitted, view.mapToGlobal(fitted.toPoint()), QPoint(), QPoint(0, 120),
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&view, &wheel);
  }
  EXPECT_NEAR(view.zoom(), std::pow(2.0, 0.5), 1e-6);
  EXPECT_NEAR(view.framePosition(node.clip, frame).x(), fitted.x(), 0.5);
  EXPECT_NEAR(
      view.framePosition(node.clip, frame + 10).x() - view.framePosition(node.clip, frame).x(),
      fittedStep * std::pow(2.0, 0.5), 0.5);

  // A drag from empty space moves the graph with the pointer.
  std::optional<QPoint> empty;
  for (int y = 5; y < view.height() && !empty; y += 3) {
    for (int x = view.width() / 3; x < view.width() * 2 / 3 && !empty; x += 7) {
      if (!view.edgeAt(QPointF(x, y)) && !view.nodeAt(QPointF(x, y))) empty = QPoint(x, y);
    }
  }
  ASSERT_TRUE(empty);
  const double before = view.framePosition(node.clip, frame).x();
  const double firstBefore = view.firstVisibleFrame();
  ASSERT_GT(firstBefore, 0.0);  // zoomed about a frame right of the left edge: room to pan back
  const double dx = std::min(20.0, 0.5 * (before - view.framePosition(node.clip, 0).x()));
  const PlayerPosition played = panel().player().position();
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, *empty);
  QMouseEvent drag(QEvent::MouseMove, QPointF(*empty) + QPointF(dx, 0.0), Qt::NoButton,
                   Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&view, &drag);
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, *empty + QPoint(int(dx), 0));
  EXPECT_NEAR(view.framePosition(node.clip, frame).x(), before + dx, 0.5);
  EXPECT_LT(view.firstVisibleFrame(), firstBefore);
  EXPECT_EQ(panel().player().position(), played) << "a pan is not a click on a node";

  // Cost labels keep clear of the clips' captions and of each other, zoomed or not.
  auto expectLabelsClear = [&view](const char* when) {
    const std::vector<QRectF> labels = view.costLabelBoxes();
    const std::vector<QRectF> captions = view.captionBoxes();
    for (std::size_t a = 0; a < labels.size(); ++a) {
      for (const QRectF& caption : captions)
        EXPECT_FALSE(labels[a].intersects(caption)) << "label " << a << " on a caption, " << when;
      for (std::size_t b = a + 1; b < labels.size(); ++b)
        EXPECT_FALSE(labels[a].intersects(labels[b]))
            << "labels " << a << ", " << b << ", " << when;
    }
  };
  expectLabelsClear("zoomed");

  QTest::keyClick(&view, Qt::Key_0);
  EXPECT_DOUBLE_EQ(view.zoom(), 1.0);
  EXPECT_NEAR(view.framePosition(node.clip, frame).x(), fitted.x(), 1e-6);
  expectLabelsClear("fitted");
  // Zooming out past the fitted scale does nothing: the whole graph is already in view.
  QTest::keyClick(&view, Qt::Key_Minus);
  EXPECT_DOUBLE_EQ(view.zoom(), 1.0);
}

TEST_F(MotionGraphPanelTest, HoveringASeamReadsOutHowFarTheCloudJumpsThere) {
  panel().setPlayerShows(PlayerShows::CloudDepth);
  ASSERT_TRUE(waitUntil(
      [&] { return !panel().cloudJob().running() && panel().playerView().cloudPointCount() > 0; },
      120000));
  const int e = firstEdge(EdgeKind::SelfLoop);
  ASSERT_GE(e, 0);
  MotionGraphView& view = panel().view();
  const QPoint at = view.edgeAnchor(e).toPoint();
  ASSERT_EQ(view.edgeAt(at), std::optional<int>(e));
  QMouseEvent move(QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(&view, &move);
  const QString readout = panel().findChild<QLabel*>(QStringLiteral("readout"))->text();
  // "...; the cloud jumps 7.5 mm at the seam as cut, 6.1 mm posed": centimetres at most, the
  // clouds of a self-loop's two frames being the same motion.
  const QRegularExpression jump(
      QStringLiteral("the cloud jumps ([0-9.]+) mm at the seam as cut, "
                     "([0-9.]+) mm posed"));
  const QRegularExpressionMatch match = jump.match(readout);
  ASSERT_TRUE(match.hasMatch()) << readout.toStdString();
  EXPECT_GT(match.captured(1).toDouble(), 0.5);
  EXPECT_LT(match.captured(1).toDouble(), 50.0);
  EXPECT_GT(match.captured(2).toDouble(), 0.5);
  EXPECT_LT(match.captured(2).toDouble(), 50.0);
  // The session's recipe is beside it: the truth. Sensor noise and segmentation keep the points
  // millimetres off the true body, never centimetres.
  const QRegularExpression truth(
      QStringLiteral("([0-9.]+) mm from the true body as cut, ([0-9.]+) mm posed"));
  const QRegularExpressionMatch fromTruth = truth.match(readout);
  ASSERT_TRUE(fromTruth.hasMatch()) << readout.toStdString();
  for (int k = 1; k <= 2; ++k) {
    EXPECT_GT(fromTruth.captured(k).toDouble(), 1.0) << readout.toStdString();
    EXPECT_LT(fromTruth.captured(k).toDouble(), 20.0) << readout.toStdString();
  }
}

TEST_F(MotionGraphPanelTest, TheWalkTimelineMarksEachSeamAndHoveringOneReadsItOut) {
  WalkTimeline& timeline = panel().walkTimeline();
  const int e = playPastFirstTransition(6);
  ASSERT_GE(e, 0);
  const GraphWalk& walk = panel().player().walk();
  ASSERT_EQ(walk.segments.size(), 2U);
  EXPECT_EQ(timeline.frameCount(), walk.frameCount());
  ASSERT_EQ(timeline.seamCount(), 1);
  EXPECT_EQ(timeline.seamEdge(0), e);
  EXPECT_EQ(timeline.seamFrame(0), walk.segments.front().frameCount() - 1);
  // The tick sits where the seam lies along the strip, and a pointer on it names the edge.
  const double share =
      static_cast<double>(timeline.seamFrame(0) + 1) / static_cast<double>(timeline.frameCount());
  EXPECT_NEAR(timeline.seamX(0) / timeline.width(), share, 0.05);
  EXPECT_EQ(timeline.seamAt(timeline.seamX(0) + 2.0), 0);
  EXPECT_EQ(timeline.seamAt(timeline.seamX(0) + 30.0), -1);
  const QPoint at(static_cast<int>(std::lround(timeline.seamX(0))), timeline.height() / 2);
  QMouseEvent move(QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(&timeline, &move);
  const QString readout = panel().findChild<QLabel*>(QStringLiteral("readout"))->text();
  EXPECT_TRUE(readout.startsWith(QStringLiteral("transition:"))) << readout.toStdString();
  QEvent leave(QEvent::Leave);
  QApplication::sendEvent(&timeline, &leave);
  EXPECT_FALSE(panel()
                   .findChild<QLabel*>(QStringLiteral("readout"))
                   ->text()
                   .startsWith(QStringLiteral("transition:")));
}

TEST_F(MotionGraphPanelTest, ACaptureWithRegisteredColourPlaysInTheCamerasColours) {
  panel().setPlayerShows(PlayerShows::CloudCamera);
  ASSERT_TRUE(waitUntil([&] { return !panel().cloudJob().running(); }, 120000));
  GraphPlayerView& view = panel().playerView();
  // The second clip has a colour stream registered to its depth, the first has none: it falls
  // back to depth.
  for (int clip = 0; clip < 2; ++clip) {
    ASSERT_TRUE(panel().player().seek(clip, 30));
    ASSERT_GT(view.cloudPointCount(), 50);
    EXPECT_EQ(view.cloudInCameraColour(), clip == 1) << "clip " << clip;
    const QString status = panel().findChild<QLabel*>(QStringLiteral("playerStatus"))->text();
    EXPECT_EQ(status.contains(QStringLiteral("no colour registered")), clip == 0)
        << status.toStdString();
  }
}

TEST_F(MotionGraphPanelTest, ExportsThePlayedWalksCloudsAsAPlySequence) {
  test::ScratchDir dir("walk-clouds");
  QString error;
  EXPECT_FALSE(panel().exportTo(QString::fromStdString((dir / "none.ply").string()), &error));
  EXPECT_TRUE(error.contains(QStringLiteral("no walk played"))) << error.toStdString();
  const int e = playPastFirstTransition(6);
  ASSERT_GE(e, 0);
  const std::int64_t frames = panel().player().walk().frameCount();
  QSignalSpy done(&panel(), &MotionGraphPanel::walkCloudsExported);
  ASSERT_TRUE(panel().exportTo(QString::fromStdString((dir / "walk.ply").string()), &error))
      << error.toStdString();
  ASSERT_TRUE(waitUntil([&] { return done.count() > 0; }, 120000));
  ASSERT_TRUE(done.front().at(0).toBool()) << done.front().at(1).toString().toStdString();
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    files += entry.path().extension() == ".ply" ? 1 : 0;
  EXPECT_EQ(files, frames);
  const auto last =
      readPointCloudFile(dir / ("walk_" + std::string(6 - std::to_string(frames - 1).size(), '0') +
                                std::to_string(frames - 1) + ".ply"));
  ASSERT_TRUE(last) << last.status().describe();
  EXPECT_GT(last->points.size(), 100U);
  // The report: the seam measured against the clips' own motion, the naive cut and the truth.
  std::ifstream in(dir / "walk_report.json");
  ASSERT_TRUE(in) << "no walk_report.json";
  const auto report = nlohmann::json::parse(in);
  EXPECT_EQ(report.at("frames").get<std::int64_t>(), frames);
  // The transition leads into the clip with registered colour: its frames keep the camera's
  // colours, the other clip's cannot.
  EXPECT_GT(report.at("coloured_frames").get<std::int64_t>(), 0);
  EXPECT_LT(report.at("coloured_frames").get<std::int64_t>(), frames);
  EXPECT_EQ(report.at("truth"), "synthetic body");
  ASSERT_EQ(report.at("seams").size(), 1U);
  const auto& seam = report.at("seams").front();
  EXPECT_EQ(seam.at("kind"), "transition");
  EXPECT_GT(seam.at("jump_m").get<double>(), 0.0);
  EXPECT_LT(seam.at("truth_surface_m").get<double>(), 0.02);
  EXPECT_LT(seam.at("truth_surface_naive_m").get<double>(), 0.05);
  EXPECT_TRUE(done.front().at(1).toString().contains(QStringLiteral("walk_report.json")));
}

TEST_F(MotionGraphPanelTest, ExportsThePlayedWalkAsAVideoOfItsClouds) {
  test::ScratchDir dir("walk-video");
  const int e = playPastFirstTransition(4);
  ASSERT_GE(e, 0);
  QSignalSpy done(&panel(), &MotionGraphPanel::walkCloudsExported);
  QString error;
  // The clouds are not loaded yet: they load first, then the video is written.
  ASSERT_TRUE(panel().exportTo(QString::fromStdString((dir / "walk.ogv").string()), &error))
      << error.toStdString();
  ASSERT_TRUE(waitUntil([&] { return done.count() > 0; }, 180000));
  ASSERT_TRUE(done.front().at(0).toBool()) << done.front().at(1).toString().toStdString();
  ASSERT_TRUE(std::filesystem::exists(dir / "walk.ogv"));
  EXPECT_GT(std::filesystem::file_size(dir / "walk.ogv"), 10000U);
  // A name that is no video is refused by name.
  EXPECT_FALSE(panel().exportTo(QString::fromStdString((dir / "walk.avi").string()), &error));
  EXPECT_TRUE(error.contains(QStringLiteral(".ogv"))) << error.toStdString();

  // Progress shows in the status bar, and its Cancel stops the video and leaves no file. A
  // longer walk, so that the video is still being written when Cancel is clicked.
  for (int k = 0; k < 90; ++k)
    QTest::keyClick(&panel(), Qt::Key_Right);
  QSignalSpy progress(&panel().walkVideoExport(), &PreviewExport::progress);
  ASSERT_TRUE(panel().exportTo(QString::fromStdString((dir / "cancelled.ogv").string()), &error))
      << error.toStdString();
  ASSERT_TRUE(waitUntil([&] { return progress.count() > 0; }, 60000));
  auto* cancel = window_->findChild<QToolButton*>(QStringLiteral("cancelJob"));
  ASSERT_NE(cancel, nullptr);
  ASSERT_TRUE(cancel->isVisible());
  cancel->click();
  ASSERT_TRUE(waitUntil([&] { return done.count() > 1; }, 10000));
  EXPECT_FALSE(done.back().at(0).toBool());
  EXPECT_TRUE(done.back().at(1).toString().contains(QStringLiteral("cancelled")));
  EXPECT_FALSE(panel().walkVideoExport().running());
  EXPECT_FALSE(std::filesystem::exists(dir / "cancelled.ogv"));
}

TEST_F(MotionGraphPanelTest, ExportsThePlayedWalkSmoothedAsCsvAndBvh) {
  test::ScratchDir dir("walk-export");
  QString error;
  // Nothing played yet: a clear refusal, no file.
  EXPECT_FALSE(panel().exportTo(QString::fromStdString((dir / "none.csv").string()), &error));
  EXPECT_TRUE(error.contains(QStringLiteral("no walk played"))) << error.toStdString();
  EXPECT_FALSE(std::filesystem::exists(dir / "none.csv"));

  const int e = playPastFirstTransition(6);
  ASSERT_GE(e, 0);
  const GraphWalk& walk = panel().player().walk();
  ASSERT_EQ(walk.segments.size(), 2U);
  PipelineParameters& parameters = window_->parameters();
  const QString smoothKey = QStringLiteral("graph.smooth_frames");
  ASSERT_EQ(parameters.intValue(smoothKey), 3);  // the default
  ASSERT_TRUE(panel().exportTo(QString::fromStdString((dir / "smooth.csv").string()), &error))
      << error.toStdString();
  parameters.setValue(smoothKey, 0);
  ASSERT_TRUE(panel().exportTo(QString::fromStdString((dir / "raw.csv").string()), &error))
      << error.toStdString();
  ASSERT_TRUE(panel().exportTo(QString::fromStdString((dir / "walk.bvh").string()), &error))
      << error.toStdString();
  // One CSV row per walk frame; with smoothing the rows next to the seam change, the others
  // stay the clips' own frames.
  auto rows = [](const std::filesystem::path& file) {
    std::vector<std::string> lines;
    std::istringstream text(test::readText(file));
    for (std::string line; std::getline(text, line);)
      lines.push_back(line);
    return lines;
  };
  const auto smooth = rows(dir / "smooth.csv");
  const auto raw = rows(dir / "raw.csv");
  ASSERT_EQ(static_cast<std::int64_t>(raw.size()), walk.frameCount() + 1);  // + header
  ASSERT_EQ(smooth.size(), raw.size());
  const auto seam = static_cast<std::size_t>(walk.segments[0].frameCount());  // first row after
  int changedNearSeam = 0;
  for (std::size_t row = 1; row < raw.size(); ++row) {
    const bool near = row + 3 >= seam && row <= seam + 3;
    if (!near) {
      EXPECT_EQ(smooth[row], raw[row]) << "row " << row;
    } else if (smooth[row] != raw[row]) {
      ++changedNearSeam;
    }
  }
  EXPECT_GE(changedNearSeam, 2);
  const std::string bvh = test::readText(dir / "walk.bvh");
  EXPECT_EQ(bvh.rfind("HIERARCHY", 0), 0U);
  EXPECT_NE(bvh.find("Frames: " + std::to_string(walk.frameCount())), std::string::npos);
}

TEST_F(MotionGraphPanelTest, ExportsJsonGraphMLDotAndNumpyArrays) {
  test::ScratchDir dir("motion-graph-export");
  QString error;
  for (const char* name : {"g.json", "g.graphml", "g.dot", "g.npz"}) {
    ASSERT_TRUE(panel().exportTo(QString::fromStdString((dir / name).string()), &error))
        << name << ": " << error.toStdString();
  }
  const Result<MotionGraph> reread = readMotionGraphJson(dir / "g.json");
  ASSERT_TRUE(reread.isOk()) << reread.status().describe();
  EXPECT_EQ(reread->nodes(), shownGraph().nodes());
  EXPECT_EQ(reread->edges(), shownGraph().edges());
  auto occurrences = [](const std::string& text, const std::string& word) {
    std::int64_t count = 0;
    for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1))
      ++count;
    return count;
  };
  const std::string graphml = test::readText(dir / "g.graphml");
  EXPECT_EQ(occurrences(graphml, "<node id="), shownGraph().nodeCount());
  EXPECT_EQ(occurrences(graphml, "<edge id="), shownGraph().edgeCount());
  const std::string dot = test::readText(dir / "g.dot");
  EXPECT_EQ(dot.rfind("// Segue motion graph", 0), 0U);
  EXPECT_EQ(occurrences(dot, " -> n"), shownGraph().edgeCount());
  const std::string python = test::pythonWithNumpy();
  ASSERT_FALSE(python.empty()) << "no python3 with numpy";
  const test::PythonRun loaded = test::runPython(
      python,
      "import sys, numpy as np\n"
      "g = np.load(sys.argv[1])\n"
      "print(len(g['nodes']), len(g['edges']), int((g['edge_kinds'] == 2).sum()))\n",
      "'" + (dir / "g.npz").string() + "'", dir.path());
  EXPECT_EQ(loaded.exitCode, 0) << loaded.err;
  EXPECT_EQ(loaded.out, std::to_string(shownGraph().nodeCount()) + " " +
                            std::to_string(shownGraph().edgeCount()) + " " +
                            std::to_string(shownGraph().edgeCount(EdgeKind::Transition)) + "\n");
  EXPECT_FALSE(panel().exportTo(QString::fromStdString((dir / "g.txt").string()), &error));
  EXPECT_FALSE(error.isEmpty());
}

}  // namespace
}  // namespace segue::app
