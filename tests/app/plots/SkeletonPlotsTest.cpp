// The plots a skeleton-only capture gets (a real MSRC-12 sequence, no depth): tracking state
// over time with the tagged action points on the time axis, the repetition profile with its
// period, and DistMotion to the current frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "plots/PlotsPanel.h"

namespace segue::app {
namespace {

using test::waitUntil;

TEST(SkeletonPlots, ASkeletonOnlyCaptureGetsThePlotsThatApplyToIt) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_10_p06.csv", msrc12);
  auto window = test::makeTestWindow();
  window->session().openCapture(msrc12);
  ASSERT_TRUE(
      waitUntil([&] { return window->session().captureCount() == 1 && window->settled(); }));
  const auto capture = window->session().capture(0);
  ASSERT_FALSE(capture->hasDepth());
  ASSERT_GE(capture->markers().size(), 8U);  // about ten tagged repetitions
  PlotsPanel& plots = window->plots();

  // No depth, so no fit: the panel shows the tracking state instead.
  EXPECT_EQ(plots.plot(), PlotsPanel::Plot::TrackingState);
  ASSERT_EQ(plots.lineSeries().size(), 3U);
  const auto& tracked = plots.lineSeries()[0];
  const auto& missing = plots.lineSeries()[2];
  ASSERT_EQ(tracked.y.size(), static_cast<std::size_t>(capture->frameCount()));
  EXPECT_DOUBLE_EQ(missing.y.front(), 1.0);  // MSRC-12 opens with frames of no skeleton
  const std::int64_t first = window->session().primary().frame;
  EXPECT_NEAR(tracked.y[static_cast<std::size_t>(first)] +
                  plots.lineSeries()[1].y[static_cast<std::size_t>(first)],
              1.0, 1e-9);
  // The current frame, then every action point, stand on the time axis.
  ASSERT_EQ(plots.style().markersX.size(), 1 + capture->markers().size());
  EXPECT_NEAR(plots.style().markersX[1],
              static_cast<double>(capture->markers().front().frame) / capture->fps(), 1e-9);

  // The repetition profile, computed in the background, marks the period it finds.
  plots.setPlot(PlotsPanel::Plot::Repetition);
  ASSERT_TRUE(waitUntil([&] { return plots.settled() && !plots.lineSeries().empty(); }));
  ASSERT_EQ(plots.style().markersX.size(), 1U);
  const double period = plots.style().markersX.front();
  // The tags' median interval on this sequence is a few seconds; the period lies near one of
  // its multiples and the profile is lower there than half-way to it.
  EXPECT_GT(period, 0.5);
  EXPECT_LT(period, 10.0);
  const auto& profile = plots.lineSeries().front();
  const auto at = [&](double lag) {
    return profile.y[static_cast<std::size_t>(std::lround(lag * capture->fps()))];
  };
  EXPECT_LT(at(period), at(period / 2.0));

  // DistMotion of every frame to the current one: zero at the current frame itself.
  plots.setPlot(PlotsPanel::Plot::DistMotionToFrame);
  ASSERT_EQ(plots.lineSeries().size(), 1U);
  // On the first skeleton the window reaches the empty frames before it: the panel says so.
  EXPECT_TRUE(plots.note().contains(QStringLiteral("not defined at frame %1").arg(first)))
      << plots.note().toStdString();
  const std::int64_t current = window->session().primary().frame + 40;
  window->session().setPrimary({.capture = 0, .frame = current});
  ASSERT_TRUE(waitUntil([&] { return window->settled(); }));
  const auto& row = plots.lineSeries().front();
  ASSERT_EQ(row.y.size(), static_cast<std::size_t>(capture->frameCount()));
  EXPECT_NEAR(row.y[static_cast<std::size_t>(current)], 0.0, 1e-6);
  double largest = 0.0;
  for (const double value : row.y) {
    if (std::isfinite(value)) largest = std::max(largest, value);
  }
  EXPECT_GT(largest, 0.05);  // other frames of the gesture are far from it
  QString error;
  test::ScratchDir dir("skeleton-plots");
  EXPECT_TRUE(plots.exportTo(QString::fromStdString((dir / "row.svg").string()), &error))
      << error.toStdString();
}

}  // namespace
}  // namespace segue::app
