// Line plots, bar charts and heatmaps written with no X display, in each of PNG, SVG and PDF:
// the data lands where the returned layout says, lines are as thick as asked in every format,
// and text stays text (SVG <text>, PDF text that pdftotext reads). PDFs are read back through
// poppler-utils (pdftoppm at 72 dpi, so one point is one pixel; pdftotext).
#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkXMLDataParser.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "RenderTestImage.h"
#include "TestPaths.h"
#include "segue/render/Heatmap.h"
#include "segue/render/Plot.h"

namespace segue::render {
namespace {

using test::near;
using test::readPng;
using test::readText;

bool havePoppler() {
  return std::system(
             "command -v pdftoppm >/dev/null 2>&1 && command -v pdftotext >/dev/null 2>&1") == 0;
}

#define SEGUE_REQUIRE_POPPLER()                                          \
  if (!havePoppler())                                                    \
  FAIL() << "pdftoppm and pdftotext (Debian package poppler-utils) are " \
            "needed: run scripts/install-deps.sh"

// The first page at 72 dpi: one pixel per point.
test::RgbImage rasterised(const std::filesystem::path& pdf) {
  std::filesystem::path prefix = pdf;
  prefix.replace_extension();
  const std::string command =
      "pdftoppm -r 72 -png -singlefile '" + pdf.string() + "' '" + prefix.string() + "-page'";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return readPng(prefix.string() + "-page.png");
}

std::string pdfText(const std::filesystem::path& pdf) {
  const std::filesystem::path text = pdf.string() + ".txt";
  const std::string command = "pdftotext '" + pdf.string() + "' '" + text.string() + "'";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return readText(text);
}

std::string hex(Rgb c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c.r, c.g, c.b);
  return text;
}

// Pixels of `colour` in column x, rows [from, to]: a line's thickness where it crosses x.
struct Crossing {
  int count = 0;
  double meanRow = 0.0;
};
Crossing crossing(const test::RgbImage& image, int x, int from, int to, Rgb colour) {
  Crossing found;
  double sum = 0.0;
  for (int y = std::max(0, from); y <= std::min(image.height - 1, to); ++y) {
    if (near(image.at(x, y), colour, 60)) {
      ++found.count;
      sum += y;
    }
  }
  if (found.count > 0) found.meanRow = sum / found.count;
  return found;
}

int inkPixels(const test::RgbImage& image) {
  return image.width * image.height - image.count({255, 255, 255}, 8);
}

TEST(FigureFormats, RunWithoutADisplay) {
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
}

// A horizontal line at y = 0.5 on fixed 0..1 axes, 3 wide: the same row and thickness in PNG
// (pixels) and PDF (points at 72 dpi), stroke-width 3 in SVG.
TEST(FigureFormats, LinePlotLineLandsOnItsRowAsThickAsAsked) {
  SEGUE_REQUIRE_POPPLER();
  test::ScratchDir dir("figure-line");
  const Rgb colour = categoricalColour(0);
  const std::vector<PlotSeries> level = {
      {.name = "level", .x = {0.0, 0.5, 1.0}, .y = {0.5, 0.5, 0.5}, .lineWidth = 3.0F}};
  const PlotStyle style{.width = 600,
                        .height = 400,
                        .title = "level line",
                        .xAxisTitle = "time (s)",
                        .yAxisTitle = "height (m)",
                        .showLegend = false,
                        .xRange = PlotRange{0.0, 1.0},
                        .yRange = PlotRange{0.0, 1.0}};
  PlotLayout layout;
  for (const char* name : {"p.png", "p.svg", "p.pdf"}) {
    const Status written = writeLinePlot(level, style, dir / name, &layout);
    ASSERT_TRUE(written.isOk()) << name << ": " << written.describe();
  }
  ASSERT_GT(layout.right - layout.left, 300.0);
  ASSERT_GT(layout.bottom - layout.top, 200.0);
  const double row = layout.pixelY(0.5);
  EXPECT_NEAR(row, (layout.top + layout.bottom) / 2.0, 1e-9);

  for (const char* name : {"p.png", "p.pdf"}) {
    SCOPED_TRACE(name);
    const test::RgbImage image =
        std::string(name) == "p.png" ? readPng(dir / name) : rasterised(dir / name);
    ASSERT_EQ(image.width, 600);
    ASSERT_EQ(image.height, 400);
    EXPECT_GT(inkPixels(image), 2000);  // not blank: line, axes, labels
    for (const double x : {0.25, 0.5, 0.75}) {
      const int column = static_cast<int>(std::lround(layout.pixelX(x)));
      const int r = static_cast<int>(std::lround(row));
      const Crossing line = crossing(image, column, r - 20, r + 20, colour);
      EXPECT_NEAR(line.meanRow, row, 2.0) << "x = " << x;
      // 3 units wide: 2-4 pixels with anti-aliasing, never a band (<= 1.5 x the width).
      EXPECT_GE(line.count, 2) << "x = " << x;
      EXPECT_LE(line.count, 4) << "x = " << x;
    }
  }
  EXPECT_NE(pdfText(dir / "p.pdf").find("level line"), std::string::npos);

  const std::string svg = readText(dir / "p.svg");
  for (const char* text : {">level line</text>", ">time (s)</text>", ">height (m)</text>"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
  EXPECT_NE(svg.find("stroke=\"" + hex(colour) + "\" stroke-width=\"3\""), std::string::npos);
  EXPECT_NE(svg.find("width=\"600pt\" height=\"400pt\" viewBox=\"0 0 600 400\""),
            std::string::npos);
}

// Two series over two categories on a fixed 0..1 axis: each bar's colour fills it up to its
// value, in every format.
TEST(FigureFormats, BarsRiseToTheirValues) {
  SEGUE_REQUIRE_POPPLER();
  test::ScratchDir dir("figure-bars");
  const BarChartData data{.categories = {"walk", "run"},
                          .series = {{.name = "sensor", .values = {0.5, 0.25}},
                                     {.name = "re-estimated", .values = {0.75, 1.0}}}};
  const PlotStyle style{.width = 640,
                        .height = 480,
                        .title = "fractions",
                        .yAxisTitle = "fraction of frames",
                        .showLegend = false,  // it would cover the tallest bar
                        .yRange = PlotRange{0.0, 1.0}};
  PlotLayout layout;
  for (const char* name : {"b.png", "b.svg", "b.pdf"}) {
    const Status written = writeBarChart(data, style, dir / name, &layout);
    ASSERT_TRUE(written.isOk()) << name << ": " << written.describe();
  }
  // Category c is centred on x = c; series k's bar covers [c - 0.4 + 0.4 k, c + 0.4 k].
  auto barCentre = [&](int category, int series) {
    return static_cast<int>(std::lround(layout.pixelX(category - 0.2 + 0.4 * series)));
  };
  for (const char* name : {"b.png", "b.pdf"}) {
    SCOPED_TRACE(name);
    const test::RgbImage image =
        std::string(name) == "b.png" ? readPng(dir / name) : rasterised(dir / name);
    ASSERT_EQ(image.width, 640);
    ASSERT_EQ(image.height, 480);
    for (int c = 0; c < 2; ++c) {
      for (int k = 0; k < 2; ++k) {
        const double value = data.series[k].values[c];
        const Crossing bar =
            crossing(image, barCentre(c, k), 0, image.height - 1, categoricalColour(k));
        // Filled from the axis up to the value, less the outline's pixel at each end.
        const double expected = layout.pixelY(0.0) - layout.pixelY(value);
        EXPECT_NEAR(bar.count, expected, 3.0) << data.categories[c] << ", " << data.series[k].name;
        EXPECT_NEAR(bar.meanRow, layout.pixelY(value / 2.0), 2.0);
      }
    }
  }
  EXPECT_NE(pdfText(dir / "b.pdf").find("fractions"), std::string::npos);
  const std::string svg = readText(dir / "b.svg");
  for (const char* text :
       {">fractions</text>", ">fraction of frames</text>", ">walk</text>", ">run</text>"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
}

// Cells take the colour map's colours where the layout puts them, in PNG and in PDF.
TEST(FigureFormats, HeatmapCellsLandWhereTheLayoutSays) {
  SEGUE_REQUIRE_POPPLER();
  test::ScratchDir dir("figure-heatmap");
  const std::int64_t rows = 10;
  const std::int64_t cols = 12;
  std::vector<float> values(static_cast<std::size_t>(rows * cols));
  for (std::int64_t i = 0; i < rows; ++i) {
    for (std::int64_t j = 0; j < cols; ++j)
      values[static_cast<std::size_t>(i * cols + j)] = static_cast<float>(i * cols + j);
  }
  HeatmapStyle style;
  style.width = 600;
  style.height = 500;
  style.title = "cells";
  style.legendTitle = "value (m)";
  style.marks = {{.row = 2, .col = 9, .kind = HeatmapMarkKind::Transition}};
  HeatmapLayout layout;
  for (const char* name : {"h.png", "h.svg", "h.pdf"}) {
    const Status written = writeHeatmap(values, rows, cols, style, dir / name, &layout);
    ASSERT_TRUE(written.isOk()) << name << ": " << written.describe();
  }
  EXPECT_GT(layout.left, 20.0);
  EXPECT_LT(layout.right, 560.0);
  EXPECT_GT(layout.top, 20.0);
  EXPECT_LT(layout.bottom, 470.0);
  const ColorMap map = ColorMap::of(ColorMapKind::Viridis);
  for (const char* name : {"h.png", "h.pdf"}) {
    SCOPED_TRACE(name);
    const test::RgbImage image =
        std::string(name) == "h.png" ? readPng(dir / name) : rasterised(dir / name);
    ASSERT_EQ(image.width, 600);
    ASSERT_EQ(image.height, 500);
    for (const auto& [i, j] :
         {std::pair{0, 0}, std::pair{9, 11}, std::pair{4, 6}, std::pair{7, 1}}) {
      const Rgb expected = map.at((i * cols + j) / static_cast<double>(rows * cols - 1));
      const Rgb seen = image.at(static_cast<int>(std::lround(layout.pixelX(j))),
                                static_cast<int>(std::lround(layout.pixelY(i))));
      EXPECT_TRUE(near(seen, expected, 8)) << "cell (" << i << ", " << j << ")";
    }
    const Rgb red = heatmapMarkStyle(HeatmapMarkKind::Transition).colour;
    EXPECT_TRUE(near(image.at(static_cast<int>(std::lround(layout.pixelX(9))),
                              static_cast<int>(std::lround(layout.pixelY(2)))),
                     red, 40));
  }
  const std::string text = pdfText(dir / "h.pdf");
  for (const char* expected : {"cells", "value (m)", "frame i", "frame j"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected;
  }
  const std::string svg = readText(dir / "h.svg");
  for (const char* expected : {">cells</text>", ">value (m)</text>", ">frame i</text>"}) {
    EXPECT_NE(svg.find(expected), std::string::npos) << expected;
  }
  EXPECT_NE(svg.find("class=\"transition\""), std::string::npos);
}

// A title made of a capture's name holds what the name holds: a bell, a NUL, bytes that are not
// UTF-8. The SVG must still be XML (VTK's expat-based parser reads it).
TEST(FigureFormats, AHostileNameInATitleKeepsTheSvgValidXml) {
  test::ScratchDir dir("figure-hostile");
  const std::vector<float> values(16, 0.5F);
  HeatmapStyle style;
  style.title = std::string("bell\a nul\0 bad\xff <&>", 22);
  ASSERT_TRUE(writeHeatmap(values, 4, 4, style, dir / "h.svg", nullptr).isOk());
  vtkNew<vtkXMLDataParser> parser;
  const std::string file = (dir / "h.svg").string();
  parser->SetFileName(file.c_str());
  EXPECT_EQ(parser->Parse(), 1) << readText(dir / "h.svg");
  const std::string svg = readText(dir / "h.svg");
  EXPECT_NE(svg.find("bell\xEF\xBF\xBD"), std::string::npos);
  EXPECT_NE(svg.find("&lt;&amp;&gt;"), std::string::npos);
}

TEST(FigureFormats, AnUnwritableFolderIsAnIoErrorAndLeavesNothing) {
  test::ScratchDir dir("figure-unwritable");
  const std::vector<PlotSeries> line = {{.name = "a", .x = {0, 1}, .y = {0, 1}}};
  for (const char* name : {"p.png", "p.svg", "p.pdf"}) {
    const Status status = writeLinePlot(line, {}, dir / "missing" / name);
    EXPECT_EQ(status.code(), StatusCode::IoError) << name;
    EXPECT_NE(status.describe().find(name), std::string::npos) << status.describe();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace segue::render
