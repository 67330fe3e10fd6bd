// Screenshots of every panel against committed baselines (tests/app/baselines/<panel>.png),
// within a tolerance for anti-aliasing and font differences. Run with SEGUE_UPDATE_BASELINES=1
// to write the baselines instead (docs/testing.md).
#include <gtest/gtest.h>

#include <QDir>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "ScreenshotRunner.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"

namespace segue::app {
namespace {

using test::waitUntil;

// Tolerances: the mean channel difference and the share of pixels that differ clearly.
constexpr double kMaxMeanDifference = 3.0;
constexpr double kMaxDifferentFraction = 0.02;

class ScreenshotTest : public ::testing::TestWithParam<const char*> {
 protected:
  static void SetUpTestSuite() {
    auto written = test::workbenchSession();
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    sessionFile_ = *written;
  }
  static std::filesystem::path sessionFile_;
};

std::filesystem::path ScreenshotTest::sessionFile_;

TEST_P(ScreenshotTest, PanelMatchesItsBaseline) {
  const QString panel = QString::fromLatin1(GetParam());
  MainWindow window({.interactive = false, .restoreLayout = false});
  window.resize(1280, 900);
  window.show();
  window.session().openSession(sessionFile_);
  ASSERT_TRUE(waitUntil([&] { return window.session().captureCount() == 2 && window.settled(); }))
      << window.lastError().toStdString();
  // Settled for a while: late repaints (a dock resized by its first content) have landed.
  ASSERT_TRUE(waitUntil([&] {
    test::settleFor(300);
    return window.settled();
  }));
  QWidget* widget = panel == QStringLiteral("window") ? &window : window.panel(panel);
  ASSERT_NE(widget, nullptr) << panel.toStdString();
  if (widget != &window) {
    window.showPanel(panel);  // tabbed panels draw only at the front
    test::settleFor(300);
  }
  const QImage shot = grabPanel(*widget);
  const QString baseline =
      QDir(QStringLiteral(SEGUE_APP_BASELINE_DIR)).filePath(panel + QStringLiteral(".png"));
  if (test::updatingBaselines()) {
    ASSERT_TRUE(shot.save(baseline)) << baseline.toStdString();
    GTEST_SKIP() << "baseline written: " << baseline.toStdString();
  }
  const QImage expected(baseline);
  ASSERT_FALSE(expected.isNull())
      << "no baseline " << baseline.toStdString()
      << ": run the test with SEGUE_UPDATE_BASELINES=1 (docs/testing.md)";
  const test::ImageDifference difference = test::compareImages(shot, expected);
  const QString actual =
      QDir(QString::fromStdString(test::binaryDir().string()))
          .filePath(QStringLiteral("screenshot-") + panel + QStringLiteral(".png"));
  ASSERT_TRUE(difference.sameSize)
      << "size " << shot.width() << "x" << shot.height() << ", baseline " << expected.width() << "x"
      << expected.height() << (shot.save(actual) ? ", this run in " : "") << actual.toStdString();
  EXPECT_LE(difference.meanAbsolute, kMaxMeanDifference) << "this run: " << actual.toStdString();
  EXPECT_LE(difference.fractionDifferent, kMaxDifferentFraction)
      << "this run: " << actual.toStdString();
  if (HasFailure()) shot.save(actual);
}

INSTANTIATE_TEST_SUITE_P(Panels, ScreenshotTest,
                         ::testing::Values("capture", "capture2", "similarity", "parameters",
                                           "plots", "timeline", "session", "graph", "transition",
                                           "response", "window"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           return std::string(param.param);
                         });

}  // namespace
}  // namespace segue::app
