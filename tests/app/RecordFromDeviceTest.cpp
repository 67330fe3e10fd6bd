// File > Record from device, through the real OpenNI2 library and Segue's virtual camera
// (LD_LIBRARY_PATH points at the build tree's openni2/ folder): the device is offered, the
// recording becomes a capture of the session shown in the capture view, the .oni file is
// written beside it, and a second recording into the same folder is refused.

#include <gtest/gtest.h>

#include <QComboBox>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSpinBox>

#include <cstdlib>

#include "AppTestSupport.h"
#include "CaptureView.h"
#include "FlatDepthCapture.h"
#include "MainWindow.h"
#include "RecordDialog.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "segue/capture/NativeFormat.h"

namespace segue::app {
namespace {

using test::waitUntil;

class RecordFromDevice : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new test::ScratchDir("record-device");
    played_ = *scratch_ / "played";
    ASSERT_TRUE(test::writeFlatDepthCapture(played_, 6, 1500, 10).isOk());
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

  // The same folder again: refused with a message, the session unchanged.
  QSignalSpy failed(&window->session(), &SessionController::failed);
  window->session().recordCapture(QString::fromStdString(uri()), 5, folder);
  ASSERT_TRUE(waitUntil([&] { return failed.count() == 1 && window->settled(); }, 30000));
  EXPECT_TRUE(failed.front()[1].toString().contains(QStringLiteral("exists already")))
      << failed.front()[1].toString().toStdString();
  EXPECT_EQ(window->session().captureCount(), 1);
}

}  // namespace
}  // namespace segue::app
