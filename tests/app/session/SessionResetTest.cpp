// State that must not lie: opening another session leaves nothing of the previous one on show,
// a heatmap cell chosen on one pair of clips is dropped when the pair changes, Save as renames
// the session in its panel, and the status bar says "up to date" only when nothing waits.
#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QLabel>
#include <QTest>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "segue/animation/Clip.h"
#include "session/SessionPanel.h"
#include "similarity/HeatmapWidget.h"
#include "similarity/SimilarityPanel.h"
#include "transition/TransitionPreviewPanel.h"

namespace segue::app {
namespace {

using test::waitUntil;

class SessionResetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto written = test::workbenchSession();
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    window_ = test::makeTestWindow();
    ASSERT_TRUE(test::openAndSettle(*window_, *written, 2, [this] {
      return window_->transitionPreview().library() != nullptr;
    }));
  }

  QString statusText() const {
    const auto* label = window_->findChild<QLabel*>(QStringLiteral("statusText"));
    return label != nullptr ? label->text() : QString();
  }

  std::unique_ptr<MainWindow> window_;
};

TEST_F(SessionResetTest, AnotherSessionShowsNothingOfThePreviousOne) {
  auto other = test::cachedSyntheticSession(
      "reset-other", {{.motion = "deep_breathing", .seconds = 1.5, .seed = 5}});
  ASSERT_TRUE(other.isOk()) << other.status().describe();
  TransitionPreviewPanel& preview = window_->transitionPreview();
  ASSERT_NE(preview.library(), nullptr);
  window_->similarity().heatmap().setSelection(std::pair<std::int64_t, std::int64_t>{5, 7});
  // What the panels hold the moment the new session is announced (after their own slots).
  bool oldClipsShown = false;
  bool oldCellShown = false;
  QObject::connect(&window_->session(), &SessionController::sessionChanged, window_.get(), [&] {
    oldClipsShown = oldClipsShown || preview.library() != nullptr || preview.preview() != nullptr ||
                    preview.sourceClip() >= 0;
    oldCellShown = oldCellShown || window_->similarity().heatmap().selection().has_value();
  });
  ASSERT_TRUE(test::openAndSettle(*window_, *other, 1, [&] {
    return preview.library() != nullptr && preview.library()->library != nullptr;
  }));
  EXPECT_FALSE(oldClipsShown) << "the previous session's clips stayed on show";
  EXPECT_FALSE(oldCellShown);
  ASSERT_EQ(preview.library()->library->size(), 1);
  EXPECT_EQ(preview.library()->library->clip(0).name(), "deep_breathing");
  EXPECT_EQ(statusText(), QStringLiteral("up to date"));
}

TEST_F(SessionResetTest, AChosenCellIsDroppedWhenTheClipsChange) {
  SimilarityPanel& similarity = window_->similarity();
  similarity.setClips(0, 0);
  ASSERT_TRUE(waitUntil([&] { return window_->settled(); }));
  similarity.heatmap().setSelection(std::pair<std::int64_t, std::int64_t>{10, 20});
  similarity.setClips(0, 1);
  EXPECT_FALSE(similarity.heatmap().selection().has_value());
  ASSERT_TRUE(waitUntil([&] { return window_->settled(); }));
  EXPECT_FALSE(similarity.heatmap().selection().has_value());
  // A cell asked for on the new pair (a motion-graph edge) is still marked.
  similarity.highlightCell(0, 4, 1, 6);
  ASSERT_TRUE(waitUntil([&] { return window_->settled(); }));
  ASSERT_TRUE(similarity.heatmap().selection().has_value());
  EXPECT_EQ(*similarity.heatmap().selection(), (std::pair<std::int64_t, std::int64_t>{4, 6}));
}

TEST_F(SessionResetTest, SaveAsRenamesTheSessionInItsPanel) {
  test::ScratchDir dir("save-as-title");
  const auto file = dir.path() / "renamed.segue.json";
  ASSERT_TRUE(window_->session().saveAs(file));
  EXPECT_TRUE(window_->sessionPanel().title().text().contains(QStringLiteral("renamed.segue.json")))
      << window_->sessionPanel().title().text().toStdString();
}

TEST(StatusTimeLeft, SaysTheTimeLeftOnceTheRateIsKnown) {
  QElapsedTimer clock;
  EXPECT_TRUE(MainWindow::timeLeftText(clock, 0.5).isEmpty());  // not started
  clock.start();
  EXPECT_TRUE(MainWindow::timeLeftText(clock, 0.5).isEmpty());  // too early to tell
  QTest::qWait(3100);
  // 3.1 s for a quarter: about 9.3 s more.
  const QString text = MainWindow::timeLeftText(clock, 0.25);
  EXPECT_TRUE(text.contains(QStringLiteral("s left"))) << text.toStdString();
  const int seconds = text.section(QStringLiteral("about "), 1).section(' ', 0, 0).toInt();
  EXPECT_GE(seconds, 9);
  EXPECT_LE(seconds, 11);
  EXPECT_TRUE(MainWindow::timeLeftText(clock, 0.001).isEmpty());
}

}  // namespace
}  // namespace segue::app
