// File > Record from device, through the real OpenNI2 library and Segue's virtual camera
// (LD_LIBRARY_PATH points at the build tree's openni2/ folder): the device is offered, the
// recording becomes a capture of the session shown in the capture view (its colour stream as
// an inset, and the cloud in the registered camera's colours), the .oni file is written beside it,
// a second recording into the same folder is refused, and the dialog's preview streams the device
// as a cloud until recording starts.

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPixmap>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QToolButton>

#include <cstdlib>

#include "AppTestSupport.h"
#include "FlatDepthCapture.h"
#include "MainWindow.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "capture/CaptureView.h"
#include "segue/capture/NativeFormat.h"
#include "session/DevicePreview.h"
#include "session/RecordDialog.h"

namespace segue::app {
namespace {

using test::waitUntil;

class RecordFromDevice : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new test::ScratchDir("record-device");
    played_ = *scratch_ / "played";
    // Colour registered to the depth: the camera plays with image registration on.
    ASSERT_TRUE(test::writeFlatDepthCapture(played_, 6, 1500, 10, true, true).isOk());
    // Announced as a device when OpenNI2 starts (the first device list of this process).
    ::setenv("SEGUE_VIRTUAL_CAMERA", played_.c_str(), 1);
  }
  static std::string uri() { return "openni2://segue-virtual://" + played_.string(); }

  static inline test::ScratchDir* scratch_ = nullptr;
  static inline std::filesystem::path played_;
};

TEST_F(RecordFromDevice, TheDialogOffersTheVirtualCameraAndTheDummyDevice) {
  const QStringList offered = RecordDialog::offeredSources();
  const QString expected =
      QString::fromStdString(uri()) + QStringLiteral("  (Segue Virtual camera)");
  EXPECT_TRUE(offered.contains(expected)) << offered.join(QStringLiteral("\n")).toStdString();
  EXPECT_TRUE(offered.contains(QStringLiteral("openni2://Dummy  (OpenNI2 test device)")));
  RecordDialog dialog;
  auto* source = dialog.findChild<QComboBox*>(QStringLiteral("recordSource"));
  ASSERT_NE(source, nullptr);
  source->setCurrentText(expected);
  dialog.findChild<QLineEdit*>(QStringLiteral("recordFolder"))
      ->setText(QStringLiteral("/tmp/take"));
  dialog.findChild<QSpinBox*>(QStringLiteral("recordFrames"))->setValue(90);
  EXPECT_EQ(dialog.source().toStdString(), uri());  // the description is not part of the URI
  EXPECT_EQ(dialog.frames(), 90);
  EXPECT_EQ(dialog.folder(), std::filesystem::path("/tmp/take"));
  EXPECT_TRUE(dialog.oniFile().empty());
  // Image registration is offered for OpenNI2 devices, off unless asked for.
  auto* registration = dialog.findChild<QCheckBox*>(QStringLiteral("recordRegistration"));
  ASSERT_NE(registration, nullptr);
  EXPECT_TRUE(registration->isEnabled());
  EXPECT_FALSE(dialog.registration());
  registration->setChecked(true);
  EXPECT_TRUE(dialog.registration());
  source->setCurrentText(QStringLiteral("other://camera"));
  EXPECT_FALSE(registration->isEnabled());
  EXPECT_FALSE(dialog.registration());
}

TEST_F(RecordFromDevice, TheRecordingBecomesACaptureOfTheSession) {
  auto window = test::makeTestWindow();
  const auto folder = *scratch_ / "take";
  const auto oni = *scratch_ / "take.oni";
  window->session().recordCapture(QString::fromStdString(uri()), 15, folder, oni);
  ASSERT_TRUE(
      waitUntil([&] { return window->session().captureCount() == 1 && window->settled(); }, 60000))
      << window->lastError().toStdString();
  const auto capture = window->session().capture(0);
  EXPECT_EQ(capture->frameCount(), 15);
  ASSERT_TRUE(capture->intrinsics().has_value());
  EXPECT_EQ(capture->intrinsics()->width, 80);
  const auto depth = capture->depthFrame(0);
  ASSERT_TRUE(depth);
  const std::uint16_t first = (*depth)->millimetres()[0];
  EXPECT_TRUE(first >= 1500 && first <= 1550 && first % 10 == 0) << first;
  EXPECT_TRUE(std::filesystem::is_regular_file(oni));
  EXPECT_TRUE(isNativeCapture(folder));
  // Shown in the main view as a cloud.
  EXPECT_EQ(window->mainView().shownFrame(), 0);
  EXPECT_GT(window->mainView().scene().cloudPointCount(), 0);

  // The device's colour stream came along: the capture's own size, each frame one of the
  // played capture's, and the view shows it as an inset in the 3D view's corner.
  ASSERT_TRUE(capture->hasColour());
  EXPECT_EQ(capture->colourSource()->width(), 40);
  EXPECT_EQ(capture->colourSource()->height(), 30);
  auto colour = capture->colourFrame(0);
  ASSERT_TRUE(colour) << colour.status().describe();
  const std::uint8_t* pixel = colour->pixel(20, 15);
  EXPECT_EQ(pixel[0] % 40, 0);
  EXPECT_EQ(pixel[1], 100);
  EXPECT_EQ(pixel[2], 200);
  const QLabel* inset = window->mainView().colourInset();
  ASSERT_TRUE(inset->isVisible());
  const QImage shown = inset->pixmap(Qt::ReturnByValue).toImage();
  ASSERT_FALSE(shown.isNull());
  EXPECT_NEAR(static_cast<double>(shown.width()) / shown.height(), 40.0 / 30.0, 0.05);
  const QColor centre = shown.pixelColor(shown.width() / 2, shown.height() / 2);
  EXPECT_EQ(centre.red(), pixel[0]);
  EXPECT_EQ(centre.green(), 100);
  EXPECT_EQ(centre.blue(), 200);
  window->mainView().setColourVisible(false);
  EXPECT_FALSE(inset->isVisible());
  window->mainView().setColourVisible(true);
  ASSERT_TRUE(waitUntil([&] { return inset->isVisible() && window->settled(); }, 30000));

  // The camera registered its depth to its colour, so the cloud can take the camera's
  // colours: every point of a flat frame is that frame's one colour.
  ASSERT_TRUE(capture->colourRegisteredToDepth());
  const auto* colouring =
      window->mainView().findChild<QComboBox*>(QStringLiteral("cloudColouring"));
  ASSERT_NE(colouring, nullptr);
  const int cameraItem = colouring->findData(static_cast<int>(render::CloudColouring::CameraImage));
  ASSERT_GE(cameraItem, 0);
  EXPECT_TRUE(qobject_cast<QStandardItemModel*>(colouring->model())->item(cameraItem)->isEnabled());
  window->mainView().setColouring(render::CloudColouring::CameraImage);
  ASSERT_TRUE(waitUntil([&] { return window->settled(); }, 30000));
  vtkDataArray* shownColours =
      window->mainView().scene().cloudData()->GetPointData()->GetArray("Colors");
  ASSERT_NE(shownColours, nullptr);
  ASSERT_EQ(shownColours->GetNumberOfTuples(), window->mainView().scene().cloudPointCount());
  for (vtkIdType i = 0; i < shownColours->GetNumberOfTuples(); ++i) {
    const double* rgb = shownColours->GetTuple3(i);
    ASSERT_EQ(rgb[0], pixel[0]) << "point " << i;
    ASSERT_EQ(rgb[1], 100.0) << "point " << i;
    ASSERT_EQ(rgb[2], 200.0) << "point " << i;
  }

  // The same folder again: refused with a message, the session unchanged.
  QSignalSpy failed(&window->session(), &SessionController::failed);
  window->session().recordCapture(QString::fromStdString(uri()), 5, folder);
  ASSERT_TRUE(waitUntil([&] { return failed.count() == 1 && window->settled(); }, 30000));
  EXPECT_TRUE(failed.front()[1].toString().contains(QStringLiteral("exists already")))
      << failed.front()[1].toString().toStdString();
  EXPECT_EQ(window->session().captureCount(), 1);

  // Registration asked of a device that cannot do it (OpenNI2's Dummy): refused with the
  // reason, nothing written.
  window->session().recordCapture(QStringLiteral("openni2://Dummy"), 5, *scratch_ / "dummy", {},
                                  true);
  ASSERT_TRUE(waitUntil([&] { return failed.count() == 2 && window->settled(); }, 30000));
  EXPECT_TRUE(failed.back()[1].toString().contains(QStringLiteral("cannot register")))
      << failed.back()[1].toString().toStdString();
  EXPECT_FALSE(std::filesystem::exists(*scratch_ / "dummy"));
  EXPECT_EQ(window->session().captureCount(), 1);
}

// A device gives depth only; with "Fit a skeleton" the recording gets a fitted track, near the
// truth of the person the virtual camera plays (a synthetic capture, frame for frame).
TEST_F(RecordFromDevice, ARecordingOfAPersonGetsAFittedSkeletonNearTheTruth) {
  const auto played = test::writeSyntheticSession(*scratch_ / "person",
                                                  {{.motion = "swinging_arms", .seconds = 1.0}});
  ASSERT_TRUE(played.isOk()) << played.status().describe();
  const auto personFolder = played->parent_path() / "swinging_arms";
  auto truthCapture = readNativeCapture(personFolder);
  ASSERT_TRUE(truthCapture.isOk()) << truthCapture.status().describe();
  const SkeletonTrack* truth = truthCapture->track(TrackRole::GroundTruth);
  ASSERT_NE(truth, nullptr);

  auto window = test::makeTestWindow();
  const auto folder = *scratch_ / "fitted-take";
  window->session().recordCapture(
      QString::fromStdString("openni2://segue-virtual://" + personFolder.string()), 20, folder, {},
      false, true);
  ASSERT_TRUE(
      waitUntil([&] { return window->session().captureCount() == 1 && window->settled(); }, 120000))
      << window->lastError().toStdString();
  EXPECT_TRUE(window->lastError().isEmpty()) << window->lastError().toStdString();
  const auto capture = window->session().capture(0);
  EXPECT_EQ(capture->track(TrackRole::Sensor), nullptr) << "the device gives no skeleton";
  const SkeletonTrack* fitted = capture->track(TrackRole::Fitted);
  ASSERT_NE(fitted, nullptr);
  ASSERT_EQ(fitted->frameCount(), 20);
  // Written into the recording: reopening it finds the track.
  auto reread = readNativeCapture(folder);
  ASSERT_TRUE(reread.isOk()) << reread.status().describe();
  EXPECT_NE(reread->track(TrackRole::Fitted), nullptr);
  // Each fitted joint near the true one (the same joint set, frame for frame).
  double sum = 0.0;
  std::int64_t joints = 0;
  for (std::int64_t f = 0; f < fitted->frameCount(); ++f) {
    for (int j = 0; j < fitted->jointCount(); ++j) {
      if (fitted->states(f)[static_cast<std::size_t>(j)] == TrackingState::NotTracked) continue;
      sum += static_cast<double>((fitted->position(f, j) - truth->position(f, j)).norm());
      ++joints;
    }
  }
  ASSERT_GT(joints, 20 * fitted->jointCount() * 9 / 10) << "most frames tracked";
  EXPECT_LT(sum / static_cast<double>(joints), 0.06) << "mean joint error, m";
  // The capture view shows the fitted track where it has a skeleton (the first frame may not:
  // a fresh start there can fail, and the next frame starts again).
  std::int64_t firstTracked = 0;
  while (firstTracked < fitted->frameCount() && !fitted->hasSkeleton(firstTracked))
    ++firstTracked;
  EXPECT_LE(firstTracked, 1);
  window->session().setPrimaryFrame(firstTracked);
  EXPECT_TRUE(waitUntil(
      [&] { return window->mainView().scene().skeletonJointCount(TrackRole::Fitted) > 0; }, 30000));
}

// File > Fit a skeleton to the capture as...: a capture already open gets a fitted skeleton,
// written with it as a new capture that joins the session.
TEST_F(RecordFromDevice, FitAsWritesTheCaptureWithAFittedTrackAndAddsIt) {
  const auto played =
      test::writeSyntheticSession(*scratch_ / "fit-as", {{.motion = "ready", .seconds = 0.7}});
  ASSERT_TRUE(played.isOk()) << played.status().describe();
  auto window = test::makeTestWindow();
  window->session().openCapture(played->parent_path() / "ready");
  ASSERT_TRUE(
      waitUntil([&] { return window->session().captureCount() == 1 && window->settled(); }, 60000));
  const auto folder = *scratch_ / "ready-fitted";
  window->session().fitCaptureAs(0, folder);
  ASSERT_TRUE(
      waitUntil([&] { return window->session().captureCount() == 2 && window->settled(); }, 120000))
      << window->lastError().toStdString();
  const auto fitted = window->session().capture(1);
  EXPECT_EQ(fitted->name(), "ready fitted");
  const SkeletonTrack* track = fitted->track(TrackRole::Fitted);
  ASSERT_NE(track, nullptr);
  EXPECT_EQ(track->frameCount(), window->session().capture(0)->frameCount());
  ASSERT_NE(fitted->track(TrackRole::GroundTruth), nullptr) << "the other tracks come along";
  EXPECT_TRUE(isNativeCapture(folder));
  // A second time into the same folder: refused, the session unchanged.
  QSignalSpy failed(&window->session(), &SessionController::failed);
  window->session().fitCaptureAs(0, folder);
  ASSERT_TRUE(waitUntil([&] { return failed.count() == 1 && window->settled(); }, 30000));
  EXPECT_TRUE(failed.front()[1].toString().contains(QStringLiteral("exists already")));
  EXPECT_EQ(window->session().captureCount(), 2);
}

TEST_F(RecordFromDevice, ThePreviewStreamsTheDeviceAsACloudUntilRecording) {
  RecordDialog dialog;
  auto* source = dialog.findChild<QComboBox*>(QStringLiteral("recordSource"));
  ASSERT_NE(source, nullptr);
  source->setCurrentText(QString::fromStdString(uri()));
  dialog.findChild<QLineEdit*>(QStringLiteral("recordFolder"))
      ->setText(QString::fromStdString((*scratch_ / "previewed").string()));
  dialog.resize(520, 560);
  dialog.show();
  DevicePreview* preview = dialog.preview();
  EXPECT_FALSE(preview->running());
  dialog.setPreviewOn(true);
  ASSERT_TRUE(waitUntil([&] { return preview->framesShown() >= 5; }, 30000))
      << preview->statusText().toStdString();
  // 80 x 60 depth at every second pixel in u and v, all readings valid.
  EXPECT_EQ(preview->pointCount(), 40 * 30);
  EXPECT_TRUE(preview->statusText().contains(QStringLiteral("80 x 60 depth")))
      << preview->statusText().toStdString();
  auto* button = dialog.findChild<QToolButton*>(QStringLiteral("recordPreview"));
  ASSERT_NE(button, nullptr);
  EXPECT_TRUE(button->isChecked());
  if (const char* shots = std::getenv("SEGUE_PREVIEW_SCREENSHOT")) {
    dialog.grab().save(QString::fromUtf8(shots));
  }
  // Off releases the device; recording (accept) stops a running preview first.
  button->click();
  EXPECT_FALSE(preview->running());
  dialog.setPreviewOn(true);
  ASSERT_TRUE(waitUntil([&] { return preview->running() && preview->framesShown() >= 1; }, 30000));
  dialog.accept();
  EXPECT_FALSE(preview->running());

  // A device that cannot be opened: the reason in the preview's status, the button released.
  RecordDialog broken;
  broken.findChild<QComboBox*>(QStringLiteral("recordSource"))
      ->setCurrentText(QStringLiteral("openni2://segue-virtual:///no/such/capture"));
  broken.show();
  broken.setPreviewOn(true);
  ASSERT_TRUE(waitUntil([&] { return !broken.preview()->running(); }, 30000));
  EXPECT_TRUE(broken.preview()->statusText().startsWith(QStringLiteral("Preview stopped")))
      << broken.preview()->statusText().toStdString();
  EXPECT_FALSE(broken.findChild<QToolButton*>(QStringLiteral("recordPreview"))->isChecked());
}

}  // namespace
}  // namespace segue::app
