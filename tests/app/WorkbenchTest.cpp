// The workbench driven as a user would: open a session, scrub, step with the keyboard, play,
// open a bad file, save. Each check looks at what the views actually hold.
#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QKeyEvent>
#include <QLabel>
#include <QMenu>
#include <QMouseEvent>
#include <QSlider>
#include <QStandardItemModel>
#include <QTest>

#include <cmath>
#include <fstream>
#include <map>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "capture/CaptureView.h"
#include "capture/ReestimationController.h"
#include "capture/TimelinePanel.h"
#include "segue/capture/DepthFrame.h"
#include "segue/capture/NativeFormat.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/session/ParameterKeys.h"
#include "segue/session/Session.h"
#include "segue/util/BuildInfo.h"
#include "session/ParametersPanel.h"
#include "session/PipelineParameters.h"

namespace segue::app {
namespace {

using test::waitUntil;

class WorkbenchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto written = test::workbenchSession();
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    sessionFile_ = *written;
  }

  void SetUp() override { window_ = test::makeTestWindow(); }

  void openSession() { ASSERT_TRUE(test::openAndSettle(*window_, sessionFile_, 2)); }

  std::shared_ptr<const Capture> primaryCapture() {
    return window_->session().capture(window_->session().primary().capture);
  }

  // Points the view should show for `frame`: every depth pixel on its stride grid.
  std::int64_t expectedCloudPoints(const Capture& capture, std::int64_t frame) {
    auto depth = capture.depthFrame(frame);
    EXPECT_TRUE(depth.isOk());
    return static_cast<std::int64_t>(depthToCloud(**depth, CloudOptions{.stride = 2}).size());
  }

  static Eigen::Vector3f shownJoint(const CaptureView& view, TrackRole role, vtkIdType index) {
    double p[3];
    view.scene().skeletonData(role)->GetPoint(index, p);
    return {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
  }

  static std::filesystem::path sessionFile_;
  std::unique_ptr<MainWindow> window_;
};

std::filesystem::path WorkbenchTest::sessionFile_;

TEST_F(WorkbenchTest, OpensASessionAndShowsItsFirstFrame) {
  openSession();
  SessionController& session = window_->session();
  EXPECT_EQ(session.captureName(0), "stretching_arms");
  EXPECT_EQ(session.captureName(1), "swinging_arms");
  EXPECT_EQ(session.primary(), (FrameRef{.capture = 0, .frame = 0}));
  // The second view starts on the other capture.
  EXPECT_EQ(session.secondary(), (FrameRef{.capture = 1, .frame = 0}));

  CaptureView& view = window_->mainView();
  EXPECT_EQ(view.shownFrame(), 0);
  const auto capture = primaryCapture();
  EXPECT_EQ(view.scene().cloudPointCount(), expectedCloudPoints(*capture, 0));
  EXPECT_GT(view.scene().cloudPointCount(), 1000);
  EXPECT_EQ(view.scene().skeletonJointCount(TrackRole::GroundTruth), 20);
  EXPECT_GT(view.scene().skeletonJointCount(TrackRole::Sensor), 0);
  EXPECT_EQ(window_->secondView().scene().cloudPointCount(),
            expectedCloudPoints(*session.capture(1), 0));
}

// Help > About names the version and the build a bug report needs, and where plugins come from.
TEST_F(WorkbenchTest, HelpAboutNamesTheVersionBuildAndPluginFolders) {
  QAction* about = nullptr;
  for (QAction* action : window_->findChildren<QAction*>()) {
    if (action->text() == QStringLiteral("&About Segue")) about = action;
  }
  ASSERT_NE(about, nullptr) << "no Help > About Segue";
  const QString text = window_->aboutText();
  EXPECT_TRUE(text.contains(QStringLiteral("Segue ") + QString::fromUtf8(segueVersion())))
      << text.toStdString();
  const QString build = QString::fromUtf8(segueBuildId());
  EXPECT_FALSE(build.isEmpty());
  EXPECT_TRUE(text.contains(QStringLiteral("Build ") + build)) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("VTK 9"))) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("plugins"))) << text.toStdString();
}

TEST_F(WorkbenchTest, CameraColouringIsOfferedOnlyForARegisteredColourStream) {
  openSession();
  const auto* colouring =
      window_->mainView().findChild<QComboBox*>(QStringLiteral("cloudColouring"));
  ASSERT_NE(colouring, nullptr);
  const int cameraItem = colouring->findData(static_cast<int>(render::CloudColouring::CameraImage));
  ASSERT_GE(cameraItem, 0);
  const QStandardItem* item =
      qobject_cast<QStandardItemModel*>(colouring->model())->item(cameraItem);
  EXPECT_FALSE(item->isEnabled());
  EXPECT_TRUE(item->toolTip().contains(QStringLiteral("no colour stream")))
      << item->toolTip().toStdString();
  // Asked for anyway (a script, a saved choice): the cloud keeps depth colours.
  CaptureView& view = window_->mainView();
  view.setColouring(render::CloudColouring::CameraImage);
  ASSERT_TRUE(waitUntil([&] { return window_->settled(); }, 30000));
  const auto capture = primaryCapture();
  const std::vector<Eigen::Vector3f> points =
      depthToCloud(**capture->depthFrame(0), CloudOptions{.stride = 2});
  vtkDataArray* shown = view.scene().cloudData()->GetPointData()->GetArray("Colors");
  ASSERT_NE(shown, nullptr);
  ASSERT_EQ(shown->GetNumberOfTuples(), static_cast<vtkIdType>(points.size()));
  const std::vector<render::Rgb> byDepth =
      render::colourByDepth(points, render::depthRange(points));
  const double* first = shown->GetTuple3(0);
  EXPECT_EQ(first[0], byDepth[0].r);
  EXPECT_EQ(first[1], byDepth[0].g);
  EXPECT_EQ(first[2], byDepth[0].b);
}

TEST_F(WorkbenchTest, ScrubbingTheSliderShowsThatFrame) {
  openSession();
  const auto capture = primaryCapture();
  const SkeletonTrack* truth = capture->track(TrackRole::GroundTruth);
  ASSERT_NE(truth, nullptr);
  QSlider& slider = window_->timeline().slider();
  EXPECT_EQ(slider.maximum(), capture->frameCount() - 1);
  // Drag through several positions quickly, as a user scrubbing does; the view ends on the last.
  for (const int value : {5, 12, 19, 33, 41}) {
    slider.setValue(value);
    QApplication::processEvents();
  }
  ASSERT_TRUE(waitUntil([this] { return window_->settled(); }));
  CaptureView& view = window_->mainView();
  EXPECT_EQ(window_->session().primary().frame, 41);
  EXPECT_EQ(view.shownFrame(), 41);
  EXPECT_EQ(view.scene().cloudPointCount(), expectedCloudPoints(*capture, 41));
  // The ground-truth skeleton drawn is frame 41's (every truth joint is tracked: ids = joints).
  const vtkIdType head = 3;
  EXPECT_TRUE(
      shownJoint(view, TrackRole::GroundTruth, head).isApprox(truth->position(41, 3), 1e-5F));
  EXPECT_FALSE(truth->position(41, 7).isApprox(truth->position(0, 7), 1e-3F))
      << "the left hand should move over 41 frames of stretching";
}

void pressKey(QWidget& window, Qt::Key key) {
  QTest::keyClick(&window, key);
  QApplication::processEvents();
}

TEST_F(WorkbenchTest, KeyboardStepsAndJumps) {
  openSession();
  const std::int64_t last = primaryCapture()->frameCount() - 1;
  SessionController& session = window_->session();
  window_->activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(window_.get()));
  pressKey(*window_, Qt::Key_Right);
  pressKey(*window_, Qt::Key_Right);
  pressKey(*window_, Qt::Key_Right);
  EXPECT_EQ(session.primary().frame, 3);
  pressKey(*window_, Qt::Key_Left);
  EXPECT_EQ(session.primary().frame, 2);
  pressKey(*window_, Qt::Key_End);
  EXPECT_EQ(session.primary().frame, last);
  pressKey(*window_, Qt::Key_Right);  // clamped at the end
  EXPECT_EQ(session.primary().frame, last);
  pressKey(*window_, Qt::Key_Home);
  EXPECT_EQ(session.primary().frame, 0);
  ASSERT_TRUE(waitUntil([this] { return window_->settled(); }));
  EXPECT_EQ(window_->mainView().shownFrame(), 0);
  pressKey(*window_, Qt::Key_Space);
  EXPECT_TRUE(window_->timeline().playing());
  pressKey(*window_, Qt::Key_Space);
  EXPECT_FALSE(window_->timeline().playing());
}

// Enter in a parameter box takes the value and gives the keyboard back: Left and Right step
// frames again instead of moving the box's cursor.
TEST_F(WorkbenchTest, EnterInAParameterBoxReturnsTheArrowKeysToTheFrames) {
  openSession();
  window_->activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(window_.get()));
  QDoubleSpinBox* box = window_->parametersPanel().spinBox(QStringLiteral("fit.threshold"));
  ASSERT_NE(box, nullptr);
  box->setFocus();
  ASSERT_TRUE(waitUntil([box] { return box->hasFocus(); }, 5000));
  box->selectAll();
  QTest::keyClicks(box, QStringLiteral("0.12"));
  QTest::keyClick(box, Qt::Key_Return);
  EXPECT_DOUBLE_EQ(window_->parameters().value(QStringLiteral("fit.threshold")), 0.12);
  EXPECT_FALSE(box->hasFocus());
  const std::int64_t before = window_->session().primary().frame;
  pressKey(*window_, Qt::Key_Right);
  pressKey(*window_, Qt::Key_Right);
  EXPECT_EQ(window_->session().primary().frame, before + 2);
}

// Sliders: a threshold spanning decades moves on a log scale (0.05 m is not squeezed into the
// slider's first pixels), and a drag with Shift held moves one step per 8 pixels.
TEST_F(WorkbenchTest, SlidersMoveFinelyWithShiftAndOnALogScaleAcrossDecades) {
  ParametersPanel& panel = window_->parametersPanel();
  QSlider* loop = panel.slider(QStringLiteral("selfloop.threshold"));  // 0.01 to 3 m
  ASSERT_NE(loop, nullptr);
  loop->setValue(loop->maximum() / 2);
  const double middle = window_->parameters().value(QStringLiteral("selfloop.threshold"));
  EXPECT_NEAR(middle, std::sqrt(0.01 * 3.0), 0.01);  // the geometric middle, 0.17 m
  window_->undoStack().undo();

  QSlider* fit = panel.slider(QStringLiteral("fit.threshold"));  // 0.02 to 0.5 m by 5 mm
  ASSERT_NE(fit, nullptr);
  EXPECT_GE(fit->width(), 70);
  const double start = window_->parameters().value(QStringLiteral("fit.threshold"));
  const QPoint handle(fit->width() / 4, fit->height() / 2);
  const auto send = [fit](QEvent::Type type, QPoint at, Qt::MouseButtons buttons) {
    QMouseEvent event(type, at, fit->mapToGlobal(at), Qt::LeftButton, buttons, Qt::ShiftModifier);
    QApplication::sendEvent(fit, &event);
  };
  send(QEvent::MouseButtonPress, handle, Qt::LeftButton);
  send(QEvent::MouseMove, handle + QPoint(16, 0), Qt::LeftButton);
  send(QEvent::MouseButtonRelease, handle + QPoint(16, 0), Qt::NoButton);
  EXPECT_NEAR(window_->parameters().value(QStringLiteral("fit.threshold")), start + 0.01, 1e-9);
}

// Kinect Studio's "save range as": I and O set the range at the main view's frame, shown on
// the timeline; it is saved as a native capture that reopens with those frames, and as a PLY
// file per frame numbered as in the capture.
TEST_F(WorkbenchTest, TheTimelinesRangeIsSavedAsANativeCaptureAndAsAPlySequence) {
  openSession();
  SessionController& session = window_->session();
  TimelinePanel& timeline = window_->timeline();
  window_->activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(window_.get()));
  EXPECT_FALSE(timeline.selection().has_value());
  session.setPrimaryFrame(5);
  pressKey(*window_, Qt::Key_I);
  session.setPrimaryFrame(14);
  pressKey(*window_, Qt::Key_O);
  ASSERT_TRUE(timeline.selection().has_value());
  EXPECT_EQ(timeline.selection()->capture, 0);
  EXPECT_EQ(timeline.selection()->frames, (FrameRange{5, 14}));
  // An out point before the in point keeps a range: it starts at the capture's first frame.
  session.setPrimaryFrame(3);
  timeline.setOutPoint();
  EXPECT_EQ(timeline.selection()->frames, (FrameRange{0, 3}));
  session.setPrimaryFrame(5);
  timeline.setInPoint();
  session.setPrimaryFrame(14);
  timeline.setOutPoint();
  EXPECT_EQ(timeline.selection()->frames, (FrameRange{5, 14}));

  test::ScratchDir scratch("timeline-range");
  bool done = false;
  bool succeeded = false;
  QString message;
  QObject::connect(&timeline, &TimelinePanel::selectionExported, [&](bool ok, const QString& text) {
    done = true;
    succeeded = ok;
    message = text;
  });
  QString error;
  const auto folder = scratch / "range";
  ASSERT_TRUE(timeline.exportSelection(QString::fromStdString(folder.string()), &error))
      << error.toStdString();
  ASSERT_TRUE(waitUntil([&] { return done; }, 60000));
  ASSERT_TRUE(succeeded) << message.toStdString();
  auto saved = readNativeCapture(folder);
  ASSERT_TRUE(saved) << saved.status().describe();
  EXPECT_EQ(saved->frameCount(), 10);
  const auto original = primaryCapture();
  auto first = saved->depthFrame(0);
  auto expected = original->depthFrame(5);
  ASSERT_TRUE(first && expected);
  EXPECT_EQ((*first)->millimetres()[1000], (*expected)->millimetres()[1000]);
  EXPECT_EQ(saved->tracks().size(), original->tracks().size());

  done = false;
  std::filesystem::create_directories(scratch / "clouds");
  ASSERT_TRUE(timeline.exportSelection(
      QString::fromStdString((scratch / "clouds" / "take.ply").string()), &error))
      << error.toStdString();
  ASSERT_TRUE(waitUntil([&] { return done; }, 120000));
  ASSERT_TRUE(succeeded) << message.toStdString();
  EXPECT_NE(message.indexOf(QStringLiteral("10 files like take_000005.ply")), -1)
      << message.toStdString();
  EXPECT_TRUE(std::filesystem::exists(scratch / "clouds" / "take_000005.ply"));
  EXPECT_TRUE(std::filesystem::exists(scratch / "clouds" / "take_000014.ply"));
  EXPECT_FALSE(std::filesystem::exists(scratch / "clouds" / "take_000015.ply"));
  // A folder that holds something is never written into.
  EXPECT_FALSE(timeline.exportSelection(QString::fromStdString(folder.string()), &error));
  EXPECT_NE(error.indexOf(QStringLiteral("not empty")), -1) << error.toStdString();
}

// The frames a researcher looks for are a key away: Ctrl+Right / Ctrl+Left go to the next and
// previous rejected frame, Ctrl+Shift+Right / Left to re-estimated ones, Ctrl+B to the worst fit.
TEST_F(WorkbenchTest, KeysJumpToRejectedReestimatedAndWorstFittingFrames) {
  openSession();
  ASSERT_TRUE(waitUntil([this] { return window_->reestimation().capture(0) != nullptr; }));
  const auto result = window_->reestimation().capture(0);
  std::vector<std::int64_t> rejected;
  std::vector<std::int64_t> reestimated;
  std::int64_t worst = -1;
  double worstFit = -1.0;
  for (std::size_t f = 0; f < result->frames.size(); ++f) {
    const FrameReestimation& frame = result->frames[f];
    if (frame.status == FrameStatus::Rejected) rejected.push_back(static_cast<std::int64_t>(f));
    if (frame.status == FrameStatus::Reestimated)
      reestimated.push_back(static_cast<std::int64_t>(f));
    if (std::isfinite(frame.fitBefore) && frame.fitBefore > worstFit) {
      worstFit = frame.fitBefore;
      worst = static_cast<std::int64_t>(f);
    }
  }
  ASSERT_GE(rejected.size(), 2U);
  ASSERT_FALSE(reestimated.empty());
  SessionController& session = window_->session();
  session.setPrimaryFrame(0);
  window_->activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(window_.get()));
  QTest::keyClick(window_.get(), Qt::Key_Right, Qt::ControlModifier);
  EXPECT_EQ(session.primary().frame, rejected[rejected[0] == 0 ? 1 : 0]);
  session.setPrimaryFrame(rejected.back());
  QTest::keyClick(window_.get(), Qt::Key_Left, Qt::ControlModifier);
  EXPECT_EQ(session.primary().frame, rejected[rejected.size() - 2]);
  QTest::keyClick(window_.get(), Qt::Key_Right, Qt::ControlModifier);
  QTest::keyClick(window_.get(), Qt::Key_Right, Qt::ControlModifier);  // none after the last
  EXPECT_EQ(session.primary().frame, rejected.back());
  session.setPrimaryFrame(0);
  QTest::keyClick(window_.get(), Qt::Key_Right, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_EQ(session.primary().frame, reestimated[reestimated[0] == 0 && reestimated.size() > 1]);
  QTest::keyClick(window_.get(), Qt::Key_B, Qt::ControlModifier);
  EXPECT_EQ(session.primary().frame, worst);
}

TEST_F(WorkbenchTest, PlaybackAdvancesPausesAndLoops) {
  openSession();
  TimelinePanel& timeline = window_->timeline();
  SessionController& session = window_->session();
  const std::int64_t frames = primaryCapture()->frameCount();
  timeline.setSpeed(4.0);
  timeline.setLooping(false);
  timeline.play();
  ASSERT_TRUE(waitUntil([&] { return session.primary().frame >= 10; }, 20000));
  timeline.pause();
  const std::int64_t paused = session.primary().frame;
  test::settleFor(300);
  EXPECT_EQ(session.primary().frame, paused);
  // Without looping, playback stops on the last frame.
  timeline.play();
  ASSERT_TRUE(waitUntil([&] { return !timeline.playing(); }, 20000));
  EXPECT_EQ(session.primary().frame, frames - 1);
  // With looping, it wraps round to the start.
  timeline.setLooping(true);
  session.setPrimaryFrame(frames - 3);
  timeline.play();
  ASSERT_TRUE(waitUntil([&] { return session.primary().frame < frames / 2; }, 20000));
  EXPECT_TRUE(timeline.playing());
  timeline.pause();
}

TEST_F(WorkbenchTest, TimelineStripClickSelectsCaptureAndFrame) {
  openSession();
  TimelineStrips& strips = window_->timeline().strips();
  ASSERT_EQ(strips.stripCount(), 2);
  EXPECT_EQ(strips.strip(0).frames, primaryCapture()->frameCount());
  // The middle of the second strip: half-way through the second capture.
  QTest::mouseClick(&strips, Qt::LeftButton, Qt::NoModifier, strips.stripRect(1).center());
  const auto second = window_->session().capture(1);
  EXPECT_EQ(window_->session().primary().capture, 1);
  EXPECT_NEAR(static_cast<double>(window_->session().primary().frame),
              (second->frameCount() - 1) / 2.0, 1.0);
  ASSERT_TRUE(waitUntil([this] { return window_->settled(); }));
  EXPECT_EQ(window_->mainView().shownFrame(), window_->session().primary().frame);
}

TEST_F(WorkbenchTest, ABadSessionFileLeavesTheOpenSessionAsItWas) {
  openSession();
  test::ScratchDir dir("bad-session");
  const auto bad = dir / "broken.segue.json";
  std::ofstream(bad) << "{\"format\": \"segue-session\", \"version\": 1, \"captures\": [";
  window_->session().openSession(bad);
  ASSERT_TRUE(waitUntil([this] { return !window_->session().busy(); }));
  EXPECT_NE(window_->lastError().toStdString().find("broken.segue.json"), std::string::npos)
      << window_->lastError().toStdString();
  EXPECT_EQ(window_->session().captureCount(), 2);
  EXPECT_EQ(window_->session().session().filePath(), sessionFile_);
}

TEST_F(WorkbenchTest, SaveAsWritesASessionThatReopens) {
  openSession();
  test::ScratchDir dir("save-as");
  // Elsewhere: the copy refers to the captures by paths relative to its own folder.
  const auto copy = dir / "copy.segue.json";
  ASSERT_TRUE(window_->session().saveAs(copy));
  EXPECT_EQ(window_->session().session().filePath(), copy);
  EXPECT_FALSE(window_->session().modified());
  const Result<Session> reread = readSession(copy);
  ASSERT_TRUE(reread.isOk()) << reread.status().describe();
  ASSERT_EQ(reread->captures().size(), 2U);
  EXPECT_EQ(reread->captures()[1].capture->frameCount(),
            window_->session().capture(1)->frameCount());
  // A folder that does not exist: a message, and the session keeps its file.
  EXPECT_FALSE(window_->session().saveAs(dir / "missing" / "x.segue.json"));
  EXPECT_EQ(window_->session().session().filePath(), copy);
}

// VTK's own keys are off in the 3D views: "3" (red/blue stereo) and "w" (wireframe) typed over
// the main view change nothing in it.
TEST_F(WorkbenchTest, VtkKeysDoNotReachTheViews) {
  openSession();
  QVTKOpenGLNativeWidget* widget = window_->mainView().vtkWidget();
  ASSERT_NE(widget, nullptr);
  vtkRenderWindow* renderWindow = widget->renderWindow();
  QTest::keyClick(widget, Qt::Key_3);
  QTest::keyClick(widget, Qt::Key_W);
  QTest::keyClick(widget, Qt::Key_S);
  EXPECT_FALSE(renderWindow->GetStereoRender());
  vtkRendererCollection* renderers = renderWindow->GetRenderers();
  renderers->InitTraversal();
  int actorsSeen = 0;
  while (vtkRenderer* renderer = renderers->GetNextItem()) {
    vtkActorCollection* actors = renderer->GetActors();
    actors->InitTraversal();
    while (vtkActor* actor = actors->GetNextActor()) {
      ++actorsSeen;
      EXPECT_NE(actor->GetProperty()->GetRepresentation(), VTK_WIREFRAME);
    }
  }
  EXPECT_GT(actorsSeen, 0);
}

// View > Camera from the front / side / top and Reset camera turn both capture views (VTK's own
// "r" reset the zoom and kept the rotation).
TEST_F(WorkbenchTest, CameraViewsLookFromTheFrontSideAndTop) {
  openSession();
  vtkCamera* camera = window_->mainView()
                          .vtkWidget()
                          ->renderWindow()
                          ->GetRenderers()
                          ->GetFirstRenderer()
                          ->GetActiveCamera();
  const auto look = [&](int view) {
    auto* action = window_->findChild<QAction*>(QStringLiteral("camera%1").arg(view));
    EXPECT_NE(action, nullptr) << view;
    if (action != nullptr) action->trigger();
    EXPECT_TRUE(waitUntil([this] { return window_->settled(); }));
    QTest::qWait(300);  // the camera is placed on the render that follows
    double direction[3];
    camera->GetDirectionOfProjection(direction);
    return Eigen::Vector3d(direction[0], direction[1], direction[2]);
  };
  camera->Azimuth(70.0);                    // a user turned the view
  EXPECT_GT(look(1).z(), 0.999);            // front: along the sensor's +z
  EXPECT_GT(std::abs(look(2).x()), 0.999);  // side: across
  EXPECT_GT(look(3).y(), 0.999);            // top: down onto the floor (+y is down)
  const Eigen::Vector3d reset = look(0);
  EXPECT_GT(reset.z(), 0.9);  // the default: from the sensor, a little to the side and below
  EXPECT_LT(reset.z(), 0.999);
}

// File > Save (Ctrl+S) writes the live parameter set, every key, every time, including a
// number typed into a box and not yet confirmed with Enter; the file reopens with them.
TEST_F(WorkbenchTest, SaveWritesEveryParameterAndTheyReopen) {
  openSession();
  test::ScratchDir dir("save");
  const auto file = dir / "saved.segue.json";
  ASSERT_TRUE(window_->session().saveAs(file));
  QAction* saveAction = nullptr;
  for (QAction* action : window_->findChildren<QAction*>()) {
    if (action->shortcut() == QKeySequence(QKeySequence::Save)) saveAction = action;
  }
  ASSERT_NE(saveAction, nullptr);

  PipelineParameters& parameters = window_->parameters();
  for (int round = 1; round <= 3; ++round) {
    std::map<std::string, double> expected;
    for (const ParameterSpec& spec : parameters.specs()) {
      // A value away from the default, on the spec's step, different every round.
      const double steps = std::floor((spec.maximum - spec.minimum) / spec.step * 0.1 * round);
      parameters.setValue(spec.key, spec.minimum + (steps + 1.0) * spec.step);
      expected[spec.key.toStdString()] = parameters.value(spec.key);
    }
    FeatureSpec features;
    features.joints = {Anatomy::Head, Anatomy::HandLeft};
    if (round == 2) features.joints.push_back(Anatomy::FootRight);
    parameters.setFeatures(features);
    // Typed, not confirmed: the box has keyboard tracking off, so only a save takes it.
    QDoubleSpinBox* typed = window_->parametersPanel().spinBox(QStringLiteral("fit.threshold"));
    ASSERT_NE(typed, nullptr);
    const double typedValue = 0.12 + 0.01 * round;
    typed->selectAll();
    QTest::keyClicks(typed, QString::number(typedValue, 'f', 3));
    expected["fit.threshold"] = typedValue;

    saveAction->trigger();
    EXPECT_FALSE(window_->session().modified()) << "round " << round;
    const Result<Session> reread = readSession(file);
    ASSERT_TRUE(reread.isOk()) << reread.status().describe();
    for (const auto& [key, value] : expected) {
      ASSERT_TRUE(reread->parameters().contains(key)) << key << ", round " << round;
      EXPECT_NEAR(reread->parameters().getDouble(key, -1.0), value, 1e-9)
          << key << ", round " << round;
    }
    EXPECT_EQ(reread->parameters().getStrings(parameter_keys::kSimilarityFeatures, {}),
              features.landmarkNames())
        << "round " << round;
  }

  // Refinement is a flag of the session too.
  auto* refine =
      window_->parametersPanel().findChild<QCheckBox*>(QStringLiteral("fit.refine.check"));
  ASSERT_NE(refine, nullptr);
  refine->click();
  saveAction->trigger();
  const Result<Session> withRefine = readSession(file);
  ASSERT_TRUE(withRefine.isOk()) << withRefine.status().describe();
  EXPECT_TRUE(withRefine->parameters().getBool(parameter_keys::kFitRefine, false));

  // Reopened, the panel shows what was saved.
  const double saved = parameters.value(QStringLiteral("selfloop.threshold"));
  window_->session().openSession(file);
  ASSERT_TRUE(waitUntil([this] { return !window_->session().busy(); }));
  EXPECT_NEAR(window_->parameters().value(QStringLiteral("selfloop.threshold")), saved, 1e-9);
  EXPECT_NEAR(window_->parametersPanel().spinBox(QStringLiteral("selfloop.threshold"))->value(),
              saved, 1e-9);
  EXPECT_TRUE(window_->parameters().refine());
  EXPECT_TRUE(refine->isChecked());
  refine->click();  // the fixture's window goes on without refinement
  ASSERT_TRUE(waitUntil([this] { return window_->settled(); }, 180000));
}

// A skeleton-only capture whose first frames carry no skeleton (MSRC-12: about 20) opens on its
// first skeleton; an empty frame says so over the view and offers the jump.
TEST(WorkbenchOnOwnFiles, AnEmptyFrameSaysWhyAndOffersTheFirstSkeleton) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_10_p06.csv", msrc12);
  auto window = test::makeTestWindow();
  window->session().openCapture(msrc12);
  ASSERT_TRUE(
      waitUntil([&] { return window->session().captureCount() == 1 && window->settled(); }));
  const SkeletonTrack& track = window->session().capture(0)->tracks().front();
  ASSERT_FALSE(track.hasSkeleton(0));
  const std::int64_t first = track.nextFrameWithSkeleton(0);
  ASSERT_GT(first, 0);
  EXPECT_EQ(window->session().primary().frame, first);
  auto* note = window->mainView().findChild<QLabel*>(QStringLiteral("emptyNote"));
  ASSERT_NE(note, nullptr);
  EXPECT_FALSE(note->isVisible());

  window->session().setPrimary({.capture = 0, .frame = 0});
  ASSERT_TRUE(waitUntil([&] { return window->settled() && note->isVisible(); }));
  EXPECT_TRUE(note->text().contains(QStringLiteral("No skeleton in this frame")))
      << note->text().toStdString();
  EXPECT_TRUE(note->text().contains(QStringLiteral("go to frame %1").arg(first)))
      << note->text().toStdString();
  emit note->linkActivated(QString::number(first));
  EXPECT_EQ(window->session().primary().frame, first);
  ASSERT_TRUE(waitUntil([&] { return window->settled() && !note->isVisible(); }));
}

}  // namespace
}  // namespace segue::app

namespace segue::app {
namespace {

// File > Export gathers every panel's export, and a screenshot of any panel is the panel as
// drawn, at its size.
TEST_F(WorkbenchTest, ExportMenuOffersEveryPanelAndScreenshotsArePanelSized) {
  openSession();
  QMenu* exportMenu = nullptr;
  for (QMenu* menu : window_->findChildren<QMenu*>()) {
    if (menu->title() == QStringLiteral("&Export")) exportMenu = menu;
  }
  ASSERT_NE(exportMenu, nullptr);
  QStringList entries;
  for (QAction* action : exportMenu->actions())
    entries << action->text();
  for (const char* entry :
       {"Similarity heatmap or matrix...", "Plot...", "Motion graph...",
        "Transition preview as PNG sequence...", "Transition preview as video...",
        "Transition preview as BVH...", "Main view's frame as a point cloud...", "Screenshot of"}) {
    EXPECT_TRUE(entries.contains(QString::fromLatin1(entry))) << entry;
  }
  const test::ScratchDir scratch("app-screenshot");
  for (const QString& name :
       {QStringLiteral("similarity"), QStringLiteral("graph"), QStringLiteral("window")}) {
    const QString file = QString::fromStdString((scratch / (name.toStdString() + ".png")).string());
    ASSERT_TRUE(window_->saveScreenshot(name, file)) << name.toStdString();
    const QImage image(file);
    QWidget* widget = name == QStringLiteral("window") ? window_.get() : window_->panel(name);
    EXPECT_EQ(image.size(), widget->size() * widget->devicePixelRatioF()) << name.toStdString();
    // Something was drawn: not one flat colour.
    const QRgb first = image.pixel(0, 0);
    bool varied = false;
    for (int y = 0; y < image.height() && !varied; y += 7) {
      for (int x = 0; x < image.width() && !varied; x += 7)
        varied = image.pixel(x, y) != first;
    }
    EXPECT_TRUE(varied) << name.toStdString();
  }
  EXPECT_FALSE(window_->saveScreenshot(QStringLiteral("no-such-panel"), QStringLiteral("x.png")));

  // The main view's frame as a cloud: it reads back as that depth frame.
  const auto cloud = scratch / "frame.pcd";
  ASSERT_TRUE(window_->exportFrameCloud(QString::fromStdString(cloud.string())))
      << window_->lastError().toStdString();
  auto back = processPluginRegistry().open(cloud);
  ASSERT_TRUE(back) << back.status().describe();
  const auto expected = (*primaryCapture()->depthFrame(0))->millimetres();
  const auto read = (*back->depthFrame(0))->millimetres();
  EXPECT_TRUE(std::equal(read.begin(), read.end(), expected.begin(), expected.end()));
  EXPECT_FALSE(window_->exportFrameCloud(QString::fromStdString((scratch / "frame.txt").string())));
  EXPECT_TRUE(window_->lastError().contains(QStringLiteral(".pcd or .ply")))
      << window_->lastError().toStdString();
}

}  // namespace
}  // namespace segue::app
