// Line plots and bar charts: right size, every series drawn in its colour, names in the SVG,
// well-formed SVG and PDF, and bad series rejected with a message.
#include "segue/render/Plot.h"

#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkXMLParser.h>

#include <cmath>

#include "RenderTestImage.h"
#include "TestPaths.h"

namespace segue::render {
namespace {

using test::readPng;
using test::readText;

std::vector<PlotSeries> twoCurves() {
  PlotSeries sine{.name = "sensor skeleton"};
  PlotSeries ramp{.name = "re-estimated"};
  for (int k = 0; k <= 100; ++k) {
    const double t = k / 30.0;
    sine.x.push_back(t);
    sine.y.push_back(0.1 + 0.05 * std::sin(2.0 * t));
    ramp.x.push_back(t);
    ramp.y.push_back(0.02 * t);
  }
  ramp.y[50] = std::nan("");  // a gap
  return {sine, ramp};
}

bool parsesAsXml(const std::string& text) {
  vtkNew<vtkXMLParser> parser;
  return parser->Parse(text.c_str()) == 1;
}

TEST(LinePlot, PngShowsEverySeriesInItsColour) {
  test::ScratchDir dir("plot-png");
  const PlotStyle style{.width = 700,
                        .height = 400,
                        .title = "fit accuracy",
                        .xAxisTitle = "time (s)",
                        .yAxisTitle = "distance (m)"};
  const auto curves = twoCurves();
  const Status written = writeLinePlot(curves, style, dir / "p.png");
  ASSERT_TRUE(written.isOk()) << written.describe();
  const test::RgbImage image = readPng(dir / "p.png");
  EXPECT_EQ(image.width, 700);
  EXPECT_EQ(image.height, 400);
  // A 2-pixel line across most of the plot: hundreds of pixels in each series' colour.
  EXPECT_GT(image.count(categoricalColour(0), 30), 300);
  EXPECT_GT(image.count(categoricalColour(1), 30), 300);
}

TEST(LinePlot, SvgKeepsTitlesAndSeriesNamesAsText) {
  test::ScratchDir dir("plot-svg");
  const PlotStyle style{.title = "fit accuracy",
                        .xAxisTitle = "time (s)",
                        .yAxisTitle = "distance (m)",
                        .markersX = {1.5}};
  ASSERT_TRUE(writeLinePlot(twoCurves(), style, dir / "p.svg").isOk());
  const std::string svg = readText(dir / "p.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0U);
  EXPECT_TRUE(parsesAsXml(svg));
  for (const char* text : {"sensor skeleton", "re-estimated", "fit accuracy", "time (s)"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
}

TEST(LinePlot, PdfIsAPdfDocument) {
  test::ScratchDir dir("plot-pdf");
  ASSERT_TRUE(writeLinePlot(twoCurves(), {.title = "curves"}, dir / "p.pdf").isOk());
  const std::string pdf = readText(dir / "p.pdf");
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0U);
  EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
  EXPECT_NE(pdf.find("/MediaBox [ 0 0 800 500 ]"), std::string::npos);
}

TEST(BarChart, GroupsOneBarPerSeriesInEachCategory) {
  test::ScratchDir dir("bars");
  // The motion-graph paper Fig. 4 layout: smoothness per motion for three methods.
  const BarChartData data{.categories = {"Motion 1", "Motion 2", "Motion 3", "Motion 4"},
                          .series = {{.name = "Kinect", .values = {0.30, 0.22, 0.41, 0.35}},
                                     {.name = "Holt filter", .values = {0.25, 0.18, 0.33, 0.30}},
                                     {.name = "proposed", .values = {0.12, 0.26, 0.20, 0.15}}}};
  const PlotStyle style{
      .width = 800, .height = 500, .title = "smoothness", .yAxisTitle = "mean DistMotion(t, t+1)"};
  ASSERT_TRUE(writeBarChart(data, style, dir / "b.png").isOk());
  const test::RgbImage image = readPng(dir / "b.png");
  EXPECT_EQ(image.width, 800);
  EXPECT_EQ(image.height, 500);
  for (int k = 0; k < 3; ++k) {
    // Filled bars: thousands of pixels of each colour.
    EXPECT_GT(image.count(categoricalColour(k), 12), 2000) << data.series[k].name;
  }
  ASSERT_TRUE(writeBarChart(data, style, dir / "b.svg").isOk());
  const std::string svg = readText(dir / "b.svg");
  EXPECT_TRUE(parsesAsXml(svg));
  for (const char* text : {"Motion 1", "Motion 4", "Kinect", "Holt filter", "proposed"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
}

TEST(LinePlot, BadSeriesAreRejected) {
  test::ScratchDir dir("plot-bad");
  std::vector<PlotSeries> uneven = {{.name = "a", .x = {0, 1, 2}, .y = {1, 2}}};
  const Status status = writeLinePlot(uneven, {}, dir / "p.png");
  EXPECT_EQ(status.code(), StatusCode::InvalidArgument);
  EXPECT_NE(status.describe().find("'a'"), std::string::npos);
  EXPECT_EQ(writeLinePlot({}, {}, dir / "p.png").code(), StatusCode::InvalidArgument);
  std::vector<PlotSeries> badX = {{.name = "b", .x = {0, std::nan("")}, .y = {1, 2}}};
  EXPECT_EQ(writeLinePlot(badX, {}, dir / "p.png").code(), StatusCode::InvalidArgument);
  EXPECT_EQ(writeLinePlot(twoCurves(), {}, dir / "p.jpg").code(), StatusCode::InvalidArgument);
  const BarChartData short_{.categories = {"x", "y"}, .series = {{.name = "s", .values = {1}}}};
  EXPECT_EQ(writeBarChart(short_, {}, dir / "b.png").code(), StatusCode::InvalidArgument);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace segue::render
