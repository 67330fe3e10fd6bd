// The Corpus panel on a `segue corpus` output of the session's own captures: it lists the clips
// with their self-loops and share of the largest strongly connected component, shows the
// overview, and finds the main view's frames at their place in the corpus; a folder that is no
// corpus output is refused with the file and the reason.

#include <gtest/gtest.h>

#include <QTableWidget>
#include <QTest>

#include "AppTestSupport.h"
#include "CliRun.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "corpus/CorpusPanel.h"
#include "similarity/HeatmapWidget.h"

namespace segue::app {
namespace {

using test::waitUntil;

class CorpusPanelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The motion-graph panel's session: each clip repeats, so each has a self-loop.
    auto written = test::cachedSyntheticSession(
        "motion-graph", {{.motion = "swinging_arms", .seconds = 5.0, .seed = 11},
                         {.motion = "spreading_arms_knees_bent", .seconds = 7.0, .seed = 12}});
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    sessionFile_ = *written;
    scratch_ = std::make_unique<test::ScratchDir>("corpus-panel");
    corpusFolder_ = scratch_->path() / "corpus";
    const auto made = test::runSegue("corpus " + test::shellQuoted(sessionFile_.parent_path()) +
                                         " --out " + test::shellQuoted(corpusFolder_) + " -q",
                                     scratch_->path());
    ASSERT_EQ(made.exitCode, 0) << made.err;
  }
  static void TearDownTestSuite() { scratch_.reset(); }

  void SetUp() override {
    window_ = test::makeTestWindow();
    ASSERT_TRUE(test::openAndSettle(*window_, sessionFile_, 2));
  }

  CorpusPanel& panel() { return window_->corpus(); }

  bool openCorpus(const std::filesystem::path& folder) {
    panel().openCorpus(QString::fromStdString(folder.string()));
    return waitUntil([this] { return panel().settled(); });
  }

  static std::filesystem::path sessionFile_;
  static std::unique_ptr<test::ScratchDir> scratch_;
  static std::filesystem::path corpusFolder_;
  std::unique_ptr<MainWindow> window_;
};

std::filesystem::path CorpusPanelTest::sessionFile_;
std::unique_ptr<test::ScratchDir> CorpusPanelTest::scratch_;
std::filesystem::path CorpusPanelTest::corpusFolder_;

TEST_F(CorpusPanelTest, ListsTheClipsWithTheirLoopsAndShowsTheOverview) {
  ASSERT_TRUE(openCorpus(corpusFolder_));
  ASSERT_NE(panel().corpus(), nullptr);
  const CorpusOutput& corpus = *panel().corpus();
  ASSERT_EQ(corpus.clips.size(), 2U);
  EXPECT_EQ(corpus.frames, 150 + 210);
  QTableWidget& clips = panel().clipTable();
  ASSERT_EQ(clips.rowCount(), 2);
  std::int64_t sccFrames = 0;
  for (int row = 0; row < 2; ++row) {
    const auto& clip =
        corpus.clips[static_cast<std::size_t>(clips.item(row, 0)->data(Qt::UserRole).toInt())];
    EXPECT_EQ(clips.item(row, 0)->text().toStdString(), clip.name);
    EXPECT_EQ(clips.item(row, 1)->text().toLongLong(), clip.frames);
    // Repeated motions: each has a self-loop, listed from -> to.
    ASSERT_TRUE(clip.loop.has_value()) << clip.noLoopReason;
    EXPECT_EQ(clips.item(row, 3)->text(),
              QStringLiteral("%1 -> %2").arg(clip.loop->from).arg(clip.loop->to));
    sccFrames += clip.sccFrames;
  }
  EXPECT_EQ(sccFrames, corpus.sccFrames);  // the per-clip shares add up to the whole
  EXPECT_TRUE(panel().overview().hasMatrix());
  EXPECT_EQ(panel().overview().frameRows(), corpus.overviewCells * corpus.overviewCellFrames);
  EXPECT_TRUE(panel().summary().contains(QStringLiteral("2 clips, 360 frames")))
      << panel().summary().toStdString();

  // Selecting a clip marks its middle on the overview's diagonal.
  clips.selectRow(1);
  const auto& second =
      corpus.clips[static_cast<std::size_t>(clips.item(1, 0)->data(Qt::UserRole).toInt())];
  ASSERT_TRUE(panel().overview().selection().has_value());
  EXPECT_EQ(panel().overview().selection()->first, second.firstCorpusFrame + second.frames / 2);
  if (const char* grabs = std::getenv("SEGUE_TEST_GRABS")) {
    window_->grab().save(QString::fromLocal8Bit(grabs) + QStringLiteral("/corpus-window.png"));
  }
}

TEST_F(CorpusPanelTest, FindsTheMainViewsFramesWhereTheCorpusHoldsThem) {
  ASSERT_TRUE(openCorpus(corpusFolder_));
  const FrameRef ref = window_->session().primary();
  const auto capture = window_->session().capture(ref.capture);
  ASSERT_TRUE(capture);
  panel().setQueryFrames(40, 99);
  panel().search();
  ASSERT_TRUE(waitUntil([this] { return panel().settled() && !panel().matches().empty(); }))
      << panel().searchStatus().toStdString();
  const MotionMatch& best = panel().matches().front();
  const CorpusOutputClip& clip = panel().corpus()->clips[static_cast<std::size_t>(best.clip)];
  // The same capture (the only one of its length) at the same frames, the same track.
  EXPECT_EQ(clip.frames, capture->frameCount());
  EXPECT_EQ(best.firstFrame, 40);
  EXPECT_EQ(best.lastFrame, 99);
  EXPECT_LT(best.cost, 1e-6F);
  EXPECT_EQ(panel().matchTable().rowCount(), static_cast<int>(panel().matches().size()));
  EXPECT_TRUE(panel().searchStatus().contains(QStringLiteral("matches in")))
      << panel().searchStatus().toStdString();
  panel().matchTable().selectRow(0);
  if (const char* grabs = std::getenv("SEGUE_TEST_GRABS")) {
    panel().grab().save(QString::fromLocal8Bit(grabs) + QStringLiteral("/corpus-panel.png"));
  }

  // Frames the capture does not have are refused before any work.
  panel().setQueryFrames(100, 5000);
  panel().search();
  EXPECT_TRUE(panel().searchStatus().contains(QStringLiteral("not a range")))
      << panel().searchStatus().toStdString();
}

TEST_F(CorpusPanelTest, AFolderThatIsNoCorpusOutputIsRefusedByName) {
  QString failure;
  QObject::connect(&panel(), &CorpusPanel::failed, [&failure](const QString& m) { failure = m; });
  ASSERT_TRUE(openCorpus(sessionFile_.parent_path()));
  EXPECT_EQ(panel().corpus(), nullptr);
  EXPECT_TRUE(failure.contains(QStringLiteral("corpus.json"))) << failure.toStdString();
  EXPECT_TRUE(panel().summary().startsWith(QStringLiteral("Could not open the corpus")));
}

}  // namespace
}  // namespace segue::app
