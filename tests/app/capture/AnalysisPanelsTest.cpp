// Re-estimation and the plots in the workbench: run on opening, shown in the timeline strips,
// the capture views and the plots, rerun (without segmenting again) when the fit threshold
// moves, and exported like any figure.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QImage>
#include <QSlider>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>

#include <algorithm>
#include <cmath>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "capture/CaptureView.h"
#include "capture/ReestimationController.h"
#include "capture/TimelinePanel.h"
#include "plots/PlotsPanel.h"
#include "segue/analysis/FitAccuracy.h"
#include "segue/analysis/HoltJointFilter.h"
#include "segue/analysis/Smoothness.h"
#include "session/ParametersPanel.h"

namespace segue::app {
namespace {

using test::waitUntil;

class AnalysisPanelsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto written = test::workbenchSession();
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    sessionFile_ = *written;
  }

  void SetUp() override {
    window_ = test::makeTestWindow();
    ASSERT_TRUE(test::openAndSettle(
        *window_, sessionFile_, 2, [this] { return window_->reestimation().outcome() != nullptr; },
        180000));
    const auto& outcome = window_->reestimation().outcome();
    ASSERT_TRUE(outcome->status.isOk()) << outcome->status.describe();
  }

  static std::filesystem::path sessionFile_;
  std::unique_ptr<MainWindow> window_;
};

std::filesystem::path AnalysisPanelsTest::sessionFile_;

TEST_F(AnalysisPanelsTest, ReestimationReachesTheTimelineAndTheViews) {
  ReestimationController& reestimation = window_->reestimation();
  for (int k = 0; k < 2; ++k) {
    const auto result = reestimation.capture(k);
    ASSERT_NE(result, nullptr);
    const auto capture = window_->session().capture(k);
    EXPECT_EQ(static_cast<std::int64_t>(result->frames.size()), capture->frameCount());
    EXPECT_EQ(result->track.frameCount(), capture->frameCount());
    EXPECT_GE(result->summary.fractionValidAfter(), result->summary.fractionValidBefore());
    // The strip shows one status per frame, in FrameStatus order.
    const StripData& strip = window_->timeline().strips().strip(k);
    ASSERT_EQ(static_cast<std::int64_t>(strip.statuses.size()), capture->frameCount());
    for (std::size_t f = 0; f < strip.statuses.size(); ++f) {
      EXPECT_EQ(strip.statuses[f], static_cast<std::uint8_t>(result->frames[f].status));
    }
    EXPECT_DOUBLE_EQ(strip.fitThreshold, 0.1);
  }
  // The main view draws the re-estimated skeleton of its frame, and names the frame's status.
  window_->session().setPrimaryFrame(20);
  ASSERT_TRUE(waitUntil([this] { return window_->settled(); }));
  const auto result = reestimation.capture(0);
  const FrameReestimation& frame = result->frames[20];
  int present = 0;
  for (const TrackingState state : result->track.states(20)) {
    present += state != TrackingState::NotTracked ? 1 : 0;
  }
  EXPECT_EQ(window_->mainView().scene().skeletonJointCount(TrackRole::Reestimated), present);
  const QString note = reestimation.frameNote({.capture = 0, .frame = 20});
  EXPECT_TRUE(note.contains(QString::fromUtf8(toString(frame.status)))) << note.toStdString();
}

// The Parameters panel's "Refine by a body fit": re-estimation runs again on the same clouds and
// keeps frames the exemplars rejected (violet in the timeline); undo takes it back.
TEST_F(AnalysisPanelsTest, TheRefineBoxFitsABodyToFailingFramesAndUndoTakesItBack) {
  ReestimationController& reestimation = window_->reestimation();
  const auto before = reestimation.outcome();
  ASSERT_FALSE(before->refined);
  auto* box = window_->parametersPanel().findChild<QCheckBox*>(QStringLiteral("fit.refine.check"));
  ASSERT_NE(box, nullptr);
  EXPECT_FALSE(box->isChecked());
  box->click();
  EXPECT_TRUE(window_->parameters().refine());
  // The session holds it, so Save writes it (and `segue reestimate` on the file refines too).
  EXPECT_TRUE(window_->session().parameters().getBool("fit.refine", false));
  ASSERT_TRUE(
      waitUntil([&] { return window_->settled() && reestimation.outcome() != before; }, 180000));
  const auto refined = reestimation.outcome();
  ASSERT_TRUE(refined->status.isOk()) << refined->status.describe();
  EXPECT_TRUE(refined->refined);
  EXPECT_EQ(refined->clouds, before->clouds);  // not segmented again
  std::int64_t frames = 0;
  for (std::size_t k = 0; k < refined->captures.size(); ++k) {
    const auto& summary = refined->captures[k]->summary;
    frames += summary.refined;
    EXPECT_GE(summary.fractionValidAfter(), before->captures[k]->summary.fractionValidAfter());
  }
  EXPECT_GT(frames, 0);
  const StripData& strip = window_->timeline().strips().strip(0);
  EXPECT_NE(std::find(strip.statuses.begin(), strip.statuses.end(),
                      static_cast<std::uint8_t>(FrameStatus::Refined)),
            strip.statuses.end());

  window_->undoStack().undo();
  EXPECT_FALSE(box->isChecked());
  EXPECT_FALSE(window_->parameters().refine());
  ASSERT_TRUE(
      waitUntil([&] { return window_->settled() && reestimation.outcome() != refined; }, 180000));
  EXPECT_FALSE(reestimation.outcome()->refined);
  EXPECT_EQ(reestimation.outcome()->captures[0]->summary.refined, 0);
}

TEST_F(AnalysisPanelsTest, AThresholdChangeRerunsReestimationOnTheSameClouds) {
  ReestimationController& reestimation = window_->reestimation();
  const auto before = reestimation.outcome();
  const double validBefore = before->captures[0]->summary.fractionValidBefore();
  QSlider* slider = window_->parametersPanel().slider(QStringLiteral("fit.threshold"));
  ASSERT_NE(slider, nullptr);
  slider->setValue(slider->maximum());  // 0.5 m: almost every sensor skeleton passes
  EXPECT_DOUBLE_EQ(window_->parameters().value(QStringLiteral("fit.threshold")), 0.5);
  ASSERT_TRUE(
      waitUntil([&] { return window_->settled() && reestimation.outcome() != before; }, 180000));
  const auto after = reestimation.outcome();
  ASSERT_TRUE(after->status.isOk()) << after->status.describe();
  EXPECT_EQ(after->clouds, before->clouds);  // not segmented again
  EXPECT_DOUBLE_EQ(after->options.thresholdMetres, 0.5);
  EXPECT_GE(after->captures[0]->summary.fractionValidBefore(), validBefore);
  EXPECT_DOUBLE_EQ(window_->timeline().strips().strip(0).fitThreshold, 0.5);
}

// The fit distribution shows every frame's fit with the threshold and a suggestion from the
// capture's own fits; taking it reruns re-estimation, is undoable, and the Parameters panel's
// warning about a mostly rejected capture follows the result.
TEST_F(AnalysisPanelsTest, TheFitDistributionSuggestsAThresholdTheUserCanTake) {
  PlotsPanel& plots = window_->plots();
  ReestimationController& reestimation = window_->reestimation();
  const auto result = reestimation.capture(0);
  plots.setPlot(PlotsPanel::Plot::FitDistribution);
  ASSERT_EQ(plots.lineSeries().size(), 3U);
  std::vector<double> fits;
  for (const FrameReestimation& frame : result->frames)
    fits.push_back(frame.fitBefore);
  const FitDistribution distribution = describeFits(fits);
  EXPECT_DOUBLE_EQ(plots.suggestedThreshold(), distribution.suggestedThreshold);
  // The step outline holds each bin's count four times (its edges): every fit is counted once.
  const render::PlotSeries& histogram = plots.lineSeries()[0];
  double counted = 0.0;
  for (std::size_t k = 1; k < histogram.y.size(); k += 4)
    counted += histogram.y[k];
  EXPECT_DOUBLE_EQ(counted, static_cast<double>(distribution.frames()));
  EXPECT_DOUBLE_EQ(plots.lineSeries()[1].x[0], reestimation.threshold());
  EXPECT_DOUBLE_EQ(plots.lineSeries()[2].x[0], distribution.suggestedThreshold);

  const bool mostlyRejected = result->summary.fractionRejected() > 0.5;
  EXPECT_EQ(window_->parametersPanel().notice().contains(QStringLiteral("stretching_arms")),
            mostlyRejected);
  auto* use = plots.findChild<QToolButton*>(QStringLiteral("useSuggestedThreshold"));
  ASSERT_NE(use, nullptr);
  ASSERT_TRUE(use->isVisible());
  const auto before = reestimation.outcome();
  use->click();
  EXPECT_NEAR(window_->parameters().value(QStringLiteral("fit.threshold")),
              distribution.suggestedThreshold, 0.0005);  // the box's step
  ASSERT_TRUE(
      waitUntil([&] { return window_->settled() && reestimation.outcome() != before; }, 180000));
  const auto after = reestimation.capture(0);
  EXPECT_NEAR(after->summary.fractionRejected(),
              distribution.shareAbove(window_->parameters().value(QStringLiteral("fit.threshold"))),
              0.3);  // re-estimation rescues some failing frames
  EXPECT_LE(after->summary.fractionRejected(), 0.5);
  EXPECT_FALSE(window_->parametersPanel().notice().contains(QStringLiteral("stretching_arms")));
  window_->undoStack().undo();
  EXPECT_DOUBLE_EQ(window_->parameters().value(QStringLiteral("fit.threshold")), 0.1);
}

// A click on a time plot shows that frame; a click on the fit distribution (no time axis) does not.
TEST_F(AnalysisPanelsTest, ClickingATimePlotSeeksToThatFrame) {
  PlotsPanel& plots = window_->plots();
  plots.setPlot(PlotsPanel::Plot::FitAccuracy);
  QWidget* chart = plots.chartWidget();
  test::settleFor(200);  // the chart lays its axes out when it renders
  const auto capture = window_->session().capture(0);
  // The widget column nearest 1.0 s on the time axis.
  int column = -1;
  double best = 1e9;
  for (int x = 0; x < chart->width(); ++x) {
    if (const auto time = plots.timeAt(QPoint(x, chart->height() / 2));
        time && std::abs(*time - 1.0) < best) {
      best = std::abs(*time - 1.0);
      column = x;
    }
  }
  ASSERT_GE(column, 0) << "no time axis on the fit plot";
  ASSERT_LT(best, 0.05);
  const double time = *plots.timeAt(QPoint(column, chart->height() / 2));
  QTest::mouseClick(chart, Qt::LeftButton, {}, QPoint(column, chart->height() / 2));
  EXPECT_EQ(window_->session().primary().frame, std::lround(time * capture->fps()));
  EXPECT_NE(window_->session().primary().frame, 0);

  plots.setPlot(PlotsPanel::Plot::FitDistribution);
  EXPECT_FALSE(plots.timeAt(QPoint(column, chart->height() / 2)).has_value());
  window_->session().setPrimaryFrame(0);
  QTest::mouseClick(chart, Qt::LeftButton, {}, QPoint(column, chart->height() / 2));
  EXPECT_EQ(window_->session().primary().frame, 0);
}

// What the frame's fit is made of: one bar per usable joint of the sensor skeleton, adding up to
// the fit the timeline and the view show; it follows the main view's frame.
TEST_F(AnalysisPanelsTest, TheFitByJointAddsUpToTheFramesFit) {
  PlotsPanel& plots = window_->plots();
  plots.setPlot(PlotsPanel::Plot::FitByJoint);
  const auto result = window_->reestimation().capture(0);
  for (const std::int64_t frame : {std::int64_t{0}, std::int64_t{17}}) {
    window_->session().setPrimaryFrame(frame);
    ASSERT_TRUE(waitUntil([this] { return window_->settled(); }));
    ASSERT_TRUE(plots.isBarChart());
    const render::BarChartData& bars = plots.barData();
    ASSERT_EQ(bars.series.size(), 1U);
    ASSERT_FALSE(bars.categories.empty()) << plots.note().toStdString();
    double sum = 0.0;
    for (const double share : bars.series[0].values)
      sum += share;
    EXPECT_NEAR(sum, result->frames[static_cast<std::size_t>(frame)].fitBefore, 1e-6) << frame;
    EXPECT_TRUE(plots.note().contains(QStringLiteral("person points")))
        << plots.note().toStdString();
  }
}

TEST_F(AnalysisPanelsTest, PlotsShowTheFitAndTheComparisons) {
  PlotsPanel& plots = window_->plots();
  const auto result = window_->reestimation().capture(0);
  plots.setPlot(PlotsPanel::Plot::FitAccuracy);
  ASSERT_EQ(plots.lineSeries().size(), 3U);
  const render::PlotSeries& sensor = plots.lineSeries()[0];
  ASSERT_EQ(sensor.y.size(), result->frames.size());
  for (std::size_t f = 0; f < sensor.y.size(); ++f) {
    const double expected = result->frames[f].fitBefore;
    if (std::isnan(expected)) {
      EXPECT_TRUE(std::isnan(sensor.y[f]));
    } else {
      EXPECT_DOUBLE_EQ(sensor.y[f], expected);
    }
  }
  EXPECT_DOUBLE_EQ(plots.lineSeries()[2].y[0], 0.1);  // the threshold line

  plots.setPlot(PlotsPanel::Plot::Validity);
  ASSERT_TRUE(plots.isBarChart());
  ASSERT_EQ(plots.barData().categories.size(), 2U);
  EXPECT_DOUBLE_EQ(plots.barData().series[0].values[0], result->summary.fractionValidBefore());
  EXPECT_DOUBLE_EQ(plots.barData().series[1].values[0], result->summary.fractionValidAfter());

  plots.setPlot(PlotsPanel::Plot::Smoothness);
  ASSERT_TRUE(waitUntil([&] { return plots.settled() && !plots.barData().series.empty(); }));
  const render::BarChartData& bars = plots.barData();
  ASSERT_EQ(bars.series.size(), 4U);
  EXPECT_EQ(bars.series[0].name, "Kinect (sensor)");
  EXPECT_EQ(bars.series[3].name, "ground truth");
  // Every bar of a capture averages the same frame pairs: those the sensor, Holt, re-estimated
  // and true tracks all define, counted in the capture's label.
  const auto capture = window_->session().capture(0);
  const auto holt = HoltJointFilter{}.run(*capture->track(TrackRole::Sensor));
  ASSERT_TRUE(holt.isOk());
  const SkeletonTrack* tracks[] = {capture->track(TrackRole::Sensor), &*holt,
                                   window_->reestimation().track(0).get(),
                                   capture->track(TrackRole::GroundTruth)};
  ASSERT_NE(tracks[2], nullptr);
  const auto common = smoothnessOnCommonPairs(tracks, SmoothnessOptions{});
  ASSERT_TRUE(common[3].isOk()) << common[3].status().describe();
  EXPECT_DOUBLE_EQ(bars.series[3].values[0], common[3]->meanDistMotion);
  EXPECT_EQ(bars.categories[0], "stretching_arms (" + std::to_string(common[3]->terms) + " pairs)");
  const auto ownTruth = smoothness(*tracks[3], SmoothnessOptions{});
  ASSERT_TRUE(ownTruth.isOk());
  if (common[2]) {
    EXPECT_DOUBLE_EQ(bars.series[2].values[0], common[2]->meanDistMotion);
    EXPECT_LT(common[3]->terms, ownTruth->terms);  // the re-estimated track's holes are left out
  } else {
    // This 2 s clip's re-estimated track has no whole pair: no bar, and the others keep theirs.
    EXPECT_TRUE(std::isnan(bars.series[2].values[0]));
    EXPECT_EQ(common[3]->terms, ownTruth->terms);
  }
  // The simulated sensor jitters: its skeleton moves less smoothly than the truth.
  EXPECT_GT(bars.series[0].values[0], bars.series[3].values[0]);

  test::ScratchDir dir("plots-export");
  QString error;
  ASSERT_TRUE(plots.exportTo(QString::fromStdString((dir / "s.svg").string()), &error))
      << error.toStdString();
  const std::string svg = test::readText(dir / "s.svg");
  for (const char* text : {"Kinect (sensor)", "Holt filter", "ground truth", "stretching_arms"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
}

TEST_F(AnalysisPanelsTest, EveryPlotExportsAsPngSvgAndPdf) {
  PlotsPanel& plots = window_->plots();
  test::ScratchDir dir("plots-every-export");
  const struct {
    PlotsPanel::Plot plot;
    const char* name;
    const char* text;  // a string the figure holds
  } cases[] = {{PlotsPanel::Plot::FitAccuracy, "fit", "threshold"},
               {PlotsPanel::Plot::Validity, "validity", "after re-estimation"},
               {PlotsPanel::Plot::Smoothness, "smoothness", "ground truth"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    plots.setPlot(c.plot);
    ASSERT_TRUE(waitUntil([&] { return plots.settled(); }));
    QString error;
    for (const char* extension : {".png", ".svg", ".pdf"}) {
      const auto file = dir / (std::string(c.name) + extension);
      ASSERT_TRUE(plots.exportTo(QString::fromStdString(file.string()), &error))
          << extension << ": " << error.toStdString();
    }
    const QImage png(QString::fromStdString((dir / (std::string(c.name) + ".png")).string()));
    EXPECT_EQ(png.size(), QSize(800, 500));  // PlotStyle's default figure size
    // Not blank: a figure has both its light background and dark ink.
    int dark = 0;
    for (int y = 0; y < png.height(); y += 4) {
      for (int x = 0; x < png.width(); x += 4)
        dark += qGray(png.pixel(x, y)) < 96 ? 1 : 0;
    }
    EXPECT_GT(dark, 50);
    const std::string svg = test::readText(dir / (std::string(c.name) + ".svg"));
    EXPECT_EQ(svg.rfind("<?xml", 0), 0U);
    EXPECT_NE(svg.find(c.text), std::string::npos) << c.text;
    EXPECT_EQ(test::readText(dir / (std::string(c.name) + ".pdf")).rfind("%PDF-", 0), 0U);
  }
  // An unknown extension is refused with a message.
  QString error;
  EXPECT_FALSE(plots.exportTo(QString::fromStdString((dir / "plot.txt").string()), &error));
  EXPECT_FALSE(error.isEmpty());
}

}  // namespace
}  // namespace segue::app
