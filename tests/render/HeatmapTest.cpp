// Heatmap figures: the pixels show the colour map where the cells are, NaN cells are neutral,
// marks land on their cells, SVG and PDF are well-formed documents with the figure's text.
#include "segue/render/Heatmap.h"

#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkXMLParser.h>

#include <cmath>
#include <limits>

#include "RenderTestImage.h"
#include "TestPaths.h"

namespace segue::render {
namespace {

using test::near;
using test::readPng;
using test::readText;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// rows x cols with values i + 2 j (min at (0, 0), max at the last cell) and one NaN row band.
std::vector<float> gradientMatrix(std::int64_t rows, std::int64_t cols) {
  std::vector<float> values(static_cast<std::size_t>(rows * cols));
  for (std::int64_t i = 0; i < rows; ++i) {
    for (std::int64_t j = 0; j < cols; ++j) {
      values[static_cast<std::size_t>(i * cols + j)] = static_cast<float>(i + 2 * j);
    }
  }
  return values;
}

TEST(Heatmap, PngHasRequestedSizeAndColoursCellsThroughTheMap) {
  test::ScratchDir dir("heatmap-png");
  const std::int64_t rows = 12;
  const std::int64_t cols = 16;
  std::vector<float> values = gradientMatrix(rows, cols);
  values[static_cast<std::size_t>(6 * cols + 4)] = kNaN;
  HeatmapStyle style;
  style.width = 640;
  style.height = 480;
  style.title = "test matrix";
  HeatmapLayout layout;
  const Status written = writeHeatmap(values, rows, cols, style, dir / "m.png", &layout);
  ASSERT_TRUE(written.isOk()) << written.describe();

  const test::RgbImage image = readPng(dir / "m.png");
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 480);
  EXPECT_DOUBLE_EQ(layout.range.low, 0.0);
  EXPECT_DOUBLE_EQ(layout.range.high, 11.0 + 30.0);
  ASSERT_GT(layout.right - layout.left, 100.0);
  ASSERT_GT(layout.bottom - layout.top, 100.0);

  const ColorMap map = ColorMap::of(ColorMapKind::Viridis);
  auto pixel = [&](std::int64_t i, std::int64_t j) {
    return image.at(static_cast<int>(std::lround(layout.pixelX(j))),
                    static_cast<int>(std::lround(layout.pixelY(i))));
  };
  // The minimum cell takes the map's low colour, the maximum its high colour.
  EXPECT_TRUE(near(pixel(0, 0), map.low(), 6));
  EXPECT_TRUE(near(pixel(rows - 1, cols - 1), map.high(), 6));
  // A middle value: 5 + 2 * 8 = 21 of 41.
  EXPECT_TRUE(near(pixel(5, 8), map.at(21.0 / 41.0), 8));
  EXPECT_TRUE(near(pixel(6, 4), style.missingColour, 6));
  // Row 0 is at the bottom.
  EXPECT_GT(layout.pixelY(0), layout.pixelY(rows - 1));
}

TEST(Heatmap, MarksAreDrawnOnTheirCells) {
  test::ScratchDir dir("heatmap-marks");
  const std::int64_t n = 20;
  std::vector<float> values(static_cast<std::size_t>(n * n), 0.0F);  // all the low colour
  values.back() = 1.0F;
  HeatmapStyle style;
  style.marks = {{.row = 4, .col = 15, .kind = HeatmapMarkKind::Transition},
                 {.row = 12, .col = 3, .kind = HeatmapMarkKind::Highlight}};
  HeatmapLayout layout;
  ASSERT_TRUE(writeHeatmap(values, n, n, style, dir / "marks.png", &layout).isOk());
  const test::RgbImage image = readPng(dir / "marks.png");
  // A filled diamond on its cell centre: the transition colour there.
  const Rgb red = heatmapMarkStyle(HeatmapMarkKind::Transition).colour;
  const int cx = static_cast<int>(std::lround(layout.pixelX(15)));
  const int cy = static_cast<int>(std::lround(layout.pixelY(4)));
  int redNearCentre = 0;
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx)
      redNearCentre += near(image.at(cx + dx, cy + dy), red, 40);
  }
  EXPECT_GE(redNearCentre, 20);
  // The square highlight: its outline is 7 pixels out from the centre.
  const Rgb cyan = heatmapMarkStyle(HeatmapMarkKind::Highlight).colour;
  const int hx = static_cast<int>(std::lround(layout.pixelX(3)));
  const int hy = static_cast<int>(std::lround(layout.pixelY(12)));
  int cyanAround = 0;
  for (int dy = -9; dy <= 9; ++dy) {
    for (int dx = -9; dx <= 9; ++dx)
      cyanAround += near(image.at(hx + dx, hy + dy), cyan, 40);
  }
  EXPECT_GE(cyanAround, 10);
  // A cell far from any mark keeps the low colour.
  const ColorMap map = ColorMap::of(ColorMapKind::Viridis);
  EXPECT_TRUE(near(image.at(static_cast<int>(std::lround(layout.pixelX(10))),
                            static_cast<int>(std::lround(layout.pixelY(10)))),
                   map.low(), 6));
}

bool parsesAsXml(const std::string& text) {
  vtkNew<vtkXMLParser> parser;
  return parser->Parse(text.c_str()) == 1;
}

TEST(Heatmap, SvgIsWellFormedWithTextAndEmbeddedCells) {
  test::ScratchDir dir("heatmap-svg");
  const std::vector<float> values = gradientMatrix(30, 40);
  HeatmapStyle style;
  style.title = "walk & run";
  style.legendTitle = "DistMotion (m)";
  style.marks = {{.row = 10, .col = 20, .kind = HeatmapMarkKind::SelfLoop}};
  ASSERT_TRUE(writeHeatmap(values, 30, 40, style, dir / "m.svg").isOk());
  const std::string svg = readText(dir / "m.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0U);
  EXPECT_TRUE(parsesAsXml(svg));
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("walk &amp; run"), std::string::npos);
  EXPECT_NE(svg.find("DistMotion (m)"), std::string::npos);
  EXPECT_NE(svg.find("frame i"), std::string::npos);
  EXPECT_NE(svg.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);  // PNG magic
  EXPECT_NE(svg.find("class=\"self-loop\""), std::string::npos);
  EXPECT_NE(svg.find("width=\"800\" height=\"700\""), std::string::npos);
}

TEST(Heatmap, PdfIsAPdfDocument) {
  test::ScratchDir dir("heatmap-pdf");
  const std::vector<float> values = gradientMatrix(25, 25);
  HeatmapStyle style;
  style.title = "pdf figure";
  ASSERT_TRUE(writeHeatmap(values, 25, 25, style, dir / "m.pdf").isOk());
  const std::string pdf = readText(dir / "m.pdf");
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0U);
  EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
  EXPECT_NE(pdf.find("/MediaBox [ 0 0 800 700 ]"), std::string::npos);
  EXPECT_NE(pdf.find("/Image"), std::string::npos);  // the cells are an embedded image
}

TEST(Heatmap, LargeMatricesAreMinPooledForDisplay) {
  test::ScratchDir dir("heatmap-pool");
  const std::int64_t rows = 3000;
  const std::int64_t cols = 50;
  std::vector<float> values(static_cast<std::size_t>(rows * cols), 5.0F);
  values[static_cast<std::size_t>(2501 * cols + 7)] = 1.0F;  // a lone minimum survives pooling
  HeatmapStyle style;
  style.maxDisplayCells = 1000;
  HeatmapLayout layout;
  ASSERT_TRUE(writeHeatmap(values, rows, cols, style, dir / "big.svg", &layout).isOk());
  EXPECT_EQ(layout.poolRows, 3);
  EXPECT_EQ(layout.poolCols, 1);
  EXPECT_EQ(layout.displayRows, 1000);
  EXPECT_EQ(layout.displayCols, 50);
  EXPECT_DOUBLE_EQ(layout.range.low, 1.0);
}

TEST(Heatmap, MinPoolKeepsBlockMinimaAndIgnoresNaN) {
  // 3 x 4 in blocks of 2 x 2: [[1 5 | nan nan] [4 2 | nan 7]] [[9 3 | nan nan]]
  const std::vector<float> values = {1, 5, kNaN, kNaN, 4, 2, kNaN, 7, 9, 3, kNaN, kNaN};
  const std::vector<float> pooled = minPool(values, 3, 4, 2, 2);
  ASSERT_EQ(pooled.size(), 4U);
  EXPECT_EQ(pooled[0], 1.0F);
  EXPECT_EQ(pooled[1], 7.0F);
  EXPECT_EQ(pooled[2], 3.0F);
  EXPECT_TRUE(std::isnan(pooled[3]));
}

TEST(Heatmap, BadInputIsAStatusNamingTheFile) {
  test::ScratchDir dir("heatmap-bad");
  const std::vector<float> values(12, 1.0F);
  const Status wrongCount = writeHeatmap(values, 3, 5, {}, dir / "m.png");
  EXPECT_EQ(wrongCount.code(), StatusCode::InvalidArgument);
  EXPECT_NE(wrongCount.describe().find("m.png"), std::string::npos);
  EXPECT_NE(wrongCount.describe().find("12 values"), std::string::npos);
  EXPECT_EQ(writeHeatmap(values, 3, 4, {}, dir / "m.bmp").code(), StatusCode::InvalidArgument);
  EXPECT_EQ(writeHeatmap({}, 0, 0, {}, dir / "m.png").code(), StatusCode::InvalidArgument);
  HeatmapStyle tiny;
  tiny.width = 10;
  EXPECT_EQ(writeHeatmap(values, 3, 4, tiny, dir / "m.png").code(), StatusCode::InvalidArgument);
  EXPECT_EQ(writeHeatmap(values, 3, 4, {}, dir / "no-such-folder" / "m.svg").code(),
            StatusCode::IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "m.png"));
}

TEST(Heatmap, AllNaNMatrixIsDrawnInTheMissingColour) {
  test::ScratchDir dir("heatmap-nan");
  const std::vector<float> values(16, kNaN);
  HeatmapLayout layout;
  ASSERT_TRUE(writeHeatmap(values, 4, 4, {}, dir / "nan.png", &layout).isOk());
  const test::RgbImage image = readPng(dir / "nan.png");
  EXPECT_TRUE(near(image.at(static_cast<int>(layout.pixelX(2)), static_cast<int>(layout.pixelY(1))),
                   HeatmapStyle{}.missingColour, 6));
}

}  // namespace
}  // namespace segue::render
