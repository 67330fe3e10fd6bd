// The similarity view and the parameters that drive it: the heatmap holds DistMotion as core
// computes it, hover and click reach the capture views, a slider change recomputes with the
// new value (and undo restores it), and every export format writes a readable file.
#include <gtest/gtest.h>

#include <QAction>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMouseEvent>
#include <QSlider>
#include <QTest>

#include <cmath>
#include <fstream>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "PythonNumpy.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "capture/CaptureView.h"
#include "segue/analysis/PoseFeatures.h"
#include "session/ParametersPanel.h"
#include "similarity/HeatmapWidget.h"
#include "similarity/SimilarityPanel.h"

namespace segue::app {
namespace {

using test::waitUntil;

class SimilarityPanelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto written = test::workbenchSession();
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    sessionFile_ = *written;
  }

  void SetUp() override {
    window_ = test::makeTestWindow();
    ASSERT_TRUE(test::openAndSettle(*window_, sessionFile_, 2,
                                    [this] { return window_->similarity().result() != nullptr; }));
  }

  PoseFeatures features(int capture, const FeatureSpec& spec = {}) {
    const SkeletonTrack* track = window_->session().capture(capture)->track(TrackRole::Sensor);
    Result<PoseFeatures> extracted = PoseFeatures::extract(*track, spec);
    EXPECT_TRUE(extracted.isOk());
    return std::move(extracted).value();
  }

  void waitForRecompute() {
    ASSERT_TRUE(waitUntil([this] { return window_->settled(); }));
  }

  static std::filesystem::path sessionFile_;
  std::unique_ptr<MainWindow> window_;
};

std::filesystem::path SimilarityPanelTest::sessionFile_;

// A capture opened on its own (an untitled session, as `segue-workbench take.csv` does) shows
// its self-similarity at once; a second capture keeps the pair the user was looking at.
TEST(SimilarityPanelOnOwnFiles, AnOpenedCaptureIsComparedWithItselfAtOnce) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_10_p06.csv", first);
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_11_p06.csv", second);
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_12_p06.csv", third);
  auto window = test::makeTestWindow();
  window->session().openCapture(first);
  SimilarityPanel& panel = window->similarity();
  ASSERT_TRUE(waitUntil([&] {
    return window->session().captureCount() == 1 && window->settled() && panel.result() != nullptr;
  }));
  EXPECT_EQ(panel.clipA(), 0);
  EXPECT_EQ(panel.clipB(), 0);
  ASSERT_TRUE(panel.result()->status.isOk()) << panel.result()->status.describe();
  EXPECT_EQ(panel.result()->frameRows, window->session().capture(0)->frameCount());

  window->session().openCapture(second);
  ASSERT_TRUE(waitUntil([&] {
    return window->session().captureCount() == 2 && window->settled() && panel.result() != nullptr;
  }));
  EXPECT_EQ(panel.clipA(), 0);
  EXPECT_EQ(panel.clipB(), 0);
  panel.setClips(0, 1);
  window->session().openCapture(third);
  ASSERT_TRUE(waitUntil([&] {
    return window->session().captureCount() == 3 && window->settled() && panel.result() != nullptr;
  }));
  EXPECT_EQ(panel.clipA(), 0);
  EXPECT_EQ(panel.clipB(), 1);
}

TEST_F(SimilarityPanelTest, HeatmapHoldsDistMotionOfTheTwoClips) {
  SimilarityPanel& panel = window_->similarity();
  panel.setClips(0, 1);
  waitForRecompute();
  const auto& result = *panel.result();
  ASSERT_TRUE(result.status.isOk()) << result.status.describe();
  const PoseFeatures a = features(0);
  const PoseFeatures b = features(1);
  EXPECT_EQ(result.frameRows, a.frameCount());
  EXPECT_EQ(result.frameCols, b.frameCount());
  HeatmapWidget& heatmap = panel.heatmap();
  // Clip B has 45 frames: DistMotion is defined for columns 4 .. 39.
  for (const auto& [i, j] : {std::pair<std::int64_t, std::int64_t>{10, 20}, {30, 5}, {45, 36}}) {
    const float expected = distMotion(a, i, b, j, 5);
    EXPECT_NEAR(heatmap.valueAt(i, j), expected, 1e-4F * std::max(1.0F, expected))
        << i << ", " << j;
  }
  EXPECT_TRUE(std::isnan(heatmap.valueAt(2, 20)));  // window of N = 5 leaves clip A
}

TEST_F(SimilarityPanelTest, HoverReadsOutAndClickShowsBothFrames) {
  SimilarityPanel& panel = window_->similarity();
  panel.setClips(0, 1);
  waitForRecompute();
  HeatmapWidget& heatmap = panel.heatmap();
  const QPoint at = heatmap.positionOf(40, 25).toPoint();
  ASSERT_EQ(heatmap.cellAt(at), (std::pair<std::int64_t, std::int64_t>{40, 25}));
  QMouseEvent move(QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(&heatmap, &move);
  QApplication::processEvents();
  ASSERT_EQ(heatmap.cellAt(at), (std::pair<std::int64_t, std::int64_t>{40, 25}));
  const QString readout = panel.findChild<QLabel*>(QStringLiteral("readout"))->text();
  EXPECT_TRUE(readout.startsWith(QStringLiteral("i = 40, j = 25, DistMotion = ")))
      << readout.toStdString();
  QTest::mouseClick(&heatmap, Qt::LeftButton, Qt::NoModifier, at);
  EXPECT_EQ(window_->session().primary(), (FrameRef{.capture = 0, .frame = 40}));
  EXPECT_EQ(window_->session().secondary(), (FrameRef{.capture = 1, .frame = 25}));
  waitForRecompute();
  EXPECT_EQ(window_->mainView().shownFrame(), 40);
  EXPECT_EQ(window_->secondView().shownFrame(), 25);
}

TEST_F(SimilarityPanelTest, WheelZoomsAboutTheCursorAndKeepsTheCell) {
  HeatmapWidget& heatmap = window_->similarity().heatmap();
  const QPointF at = heatmap.positionOf(30, 30);
  const auto before = heatmap.cellAt(at);
  QWheelEvent wheel(at, QPointF(heatmap.mapToGlobal(at.toPoint())), QPoint(), QPoint(0, 240),
                    Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&heatmap, &wheel);
  EXPECT_GT(heatmap.zoom(), 1.5);
  EXPECT_EQ(heatmap.cellAt(at), before);
  // Two frames apart are now further apart on screen.
  EXPECT_GT(heatmap.positionOf(30, 32).x() - heatmap.positionOf(30, 30).x(), 2.0 * 1.5);
}

TEST_F(SimilarityPanelTest, MovingTheWindowSliderRecomputesWithTheNewWindowAndUndoRestoresIt) {
  SimilarityPanel& panel = window_->similarity();
  HeatmapWidget& heatmap = panel.heatmap();
  // Row 5 is a window centre for N = 5 (first is N - 1 = 4) but not for N = 8 (first is 7).
  ASSERT_TRUE(std::isfinite(heatmap.valueAt(5, 30)));
  const std::uint64_t runsBefore = panel.job().generation();
  QSlider* slider = window_->parametersPanel().slider(QStringLiteral("similarity.window"));
  ASSERT_NE(slider, nullptr);
  // A drag across 6, 7, 8: the recomputation waits for the drag to pause, then runs once.
  for (const int window : {6, 7, 8}) {
    slider->setValue(window - 1);  // the slider counts steps from the minimum of 1
    QApplication::processEvents();
  }
  EXPECT_EQ(window_->parameters().intValue(QStringLiteral("similarity.window")), 8);
  waitForRecompute();
  EXPECT_EQ(panel.job().generation(), runsBefore + 1);
  EXPECT_TRUE(std::isnan(heatmap.valueAt(5, 30)));
  const PoseFeatures a = features(0);
  EXPECT_NEAR(heatmap.valueAt(20, 40), distMotion(a, 20, a, 40, 8), 1e-4F);
  EXPECT_TRUE(window_->session().modified());
  // One undo step takes back the whole drag.
  window_->undoStack().undo();
  EXPECT_EQ(window_->parameters().intValue(QStringLiteral("similarity.window")), 5);
  EXPECT_EQ(slider->value(), 4);
  waitForRecompute();
  EXPECT_TRUE(std::isfinite(heatmap.valueAt(5, 30)));
  EXPECT_NEAR(heatmap.valueAt(20, 40), distMotion(a, 20, a, 40, 5), 1e-4F);
}

TEST_F(SimilarityPanelTest, FeaturePointsFromTheMenuRecomputeAndUndoRestoresThem) {
  SimilarityPanel& panel = window_->similarity();
  HeatmapWidget& heatmap = panel.heatmap();
  const PoseFeatures paper = features(0);
  ASSERT_NEAR(heatmap.valueAt(20, 40), distMotion(paper, 20, paper, 40, 5), 1e-4F);
  ParametersPanel& parameters = window_->parametersPanel();
  // Untick both feet, tick both elbows, then take the camera frame: each is one undo step.
  for (const char* name : {"FootLeft", "FootRight", "ElbowLeft", "ElbowRight", "camera"}) {
    QAction* action = parameters.featureAction(QString::fromLatin1(name));
    ASSERT_NE(action, nullptr) << name;
    action->trigger();
  }
  FeatureSpec expected;
  expected.joints = {Anatomy::Head, Anatomy::ElbowLeft, Anatomy::HandLeft, Anatomy::ElbowRight,
                     Anatomy::HandRight};
  expected.frame = FeatureFrame::Camera;
  EXPECT_EQ(window_->parameters().features(), expected);
  waitForRecompute();
  const PoseFeatures chosen = features(0, expected);
  EXPECT_NEAR(heatmap.valueAt(20, 40), distMotion(chosen, 20, chosen, 40, 5), 1e-4F);
  EXPECT_GT(std::abs(distMotion(chosen, 20, chosen, 40, 5) - distMotion(paper, 20, paper, 40, 5)),
            1e-3F);  // the check above tells the two sets apart
  // The last landmark cannot be unticked: a DistPose needs a feature.
  for (const char* name : {"Head", "ElbowLeft", "HandLeft", "ElbowRight", "HandRight"}) {
    parameters.featureAction(QString::fromLatin1(name))->trigger();
  }
  EXPECT_EQ(window_->parameters().features().joints, std::vector<Anatomy>{Anatomy::HandRight});
  EXPECT_TRUE(parameters.featureAction(QStringLiteral("HandRight"))->isChecked());
  // Saved with the session as landmark names.
  test::ScratchDir dir("features-save");
  window_->parameters().store(window_->session().parameters());
  ASSERT_TRUE(window_->session().saveAs(dir / "f.segue.json"));
  const Result<Session> reread = readSession(dir / "f.segue.json");
  ASSERT_TRUE(reread.isOk()) << reread.status().describe();
  EXPECT_EQ(reread->parameters().getStrings("similarity.features", {}),
            std::vector<std::string>{"HandRight"});
  EXPECT_EQ(reread->parameters().getString("similarity.featureFrame", ""), "camera");
  // Undo walks back to the paper's set, and the heatmap with it.
  while (window_->undoStack().canUndo())
    window_->undoStack().undo();
  EXPECT_EQ(window_->parameters().features(), FeatureSpec{});
  EXPECT_TRUE(parameters.featureAction(QStringLiteral("FootLeft"))->isChecked());
  waitForRecompute();
  EXPECT_NEAR(heatmap.valueAt(20, 40), distMotion(paper, 20, paper, 40, 5), 1e-4F);
}

TEST_F(SimilarityPanelTest, ParametersAreSavedWithTheSession) {
  window_->parametersPanel().spinBox(QStringLiteral("transition.threshold"))->setValue(0.45);
  test::ScratchDir dir("parameters-save");
  // What File > Save does: the parameters go into the session, then it is written.
  window_->parameters().store(window_->session().parameters());
  ASSERT_TRUE(window_->session().saveAs(dir / "p.segue.json"));
  const Result<Session> reread = readSession(dir / "p.segue.json");
  ASSERT_TRUE(reread.isOk()) << reread.status().describe();
  EXPECT_DOUBLE_EQ(reread->parameters().getDouble("transition.threshold", 0.0), 0.45);
  EXPECT_EQ(reread->parameters().getInt("similarity.window", 0), 5);
}

TEST_F(SimilarityPanelTest, ExportsFiguresAndMatrices) {
  SimilarityPanel& panel = window_->similarity();
  test::ScratchDir dir("similarity-export");
  QString error;
  for (const char* name : {"s.png", "s.svg", "s.pdf", "s.npy", "s.npz", "s.csv"}) {
    ASSERT_TRUE(panel.exportTo(QString::fromStdString((dir / name).string()), &error))
        << name << ": " << error.toStdString();
  }
  const QImage png(QString::fromStdString((dir / "s.png").string()));
  EXPECT_EQ(png.size(), QSize(800, 700));
  const std::string svg = test::readText(dir / "s.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0U);
  EXPECT_NE(svg.find("DistMotion, stretching_arms x stretching_arms"), std::string::npos);
  EXPECT_EQ(test::readText(dir / "s.pdf").rfind("%PDF-", 0), 0U);
  const auto& result = *panel.result();
  const std::string npy = test::readText(dir / "s.npy");
  EXPECT_EQ(npy.rfind("\x93NUMPY", 0), 0U);
  const std::string shape =
      "(" + std::to_string(result.rows) + ", " + std::to_string(result.cols) + ")";
  EXPECT_NE(npy.find(shape), std::string::npos) << shape;
  EXPECT_EQ(npy.size(), npy.find('\n') + 1 + 4 * result.values.size());
  // The archive holds the same matrix, with the frames of each row and column and N.
  const std::string python = test::pythonWithNumpy();
  ASSERT_FALSE(python.empty()) << "no python3 with numpy";
  const test::PythonRun loaded = test::runPython(
      python,
      "import sys, numpy as np\n"
      "a = np.load(sys.argv[1]); z = np.load(sys.argv[2])\n"
      "assert np.array_equal(a, z['distances'], equal_nan=True)\n"
      "assert z['row_frame_counts'].sum() == int(sys.argv[3]), z['row_frame_counts']\n"
      "assert str(z['row_capture']) == 'stretching_arms'\n"
      "print(int(z['window']))\n",
      "'" + (dir / "s.npy").string() + "' '" + (dir / "s.npz").string() + "' " +
          std::to_string(result.frameRows),
      dir.path());
  EXPECT_EQ(loaded.exitCode, 0) << loaded.err;
  EXPECT_GT(result.window, 0);
  EXPECT_EQ(loaded.out, std::to_string(result.window) + "\n");
  std::ifstream csv(dir / "s.csv");
  std::string line;
  std::int64_t lines = 0;
  while (std::getline(csv, line)) {
    ++lines;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), result.cols - 1);
  }
  EXPECT_EQ(lines, result.rows);
  EXPECT_FALSE(panel.exportTo(QString::fromStdString((dir / "none" / "s.png").string()), &error));
  EXPECT_FALSE(error.isEmpty());
}

}  // namespace
}  // namespace segue::app
