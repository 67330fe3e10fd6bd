#pragma once
// A colour-mapped matrix (similarity, distance) written as a figure: cells, colour bar with its
// title, axis titles, and optional marks (self-loops, transition edges) on chosen cells. Drawn
// without OpenGL: it needs no display.
//
//   render::HeatmapStyle style;
//   style.title = "DistMotion, walk x walk";
//   Status written = render::writeHeatmap(matrix.values(), matrix.rows(), matrix.cols(), style,
//                                         "similarity.png");   // .png, .svg or .pdf
//
// Cell (i, j) covers x in [j, j + 1) and y in [i, i + 1): the axes read frame indices, row 0 at
// the bottom. Matrices larger than `maxDisplayCells` on a side are min-pooled for display (the
// minimum is what similarity readers look for); marks keep their frame coordinates.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "segue/render/ColorMap.h"
#include "segue/util/Status.h"

namespace segue::render {

enum class HeatmapMarkKind : std::uint8_t {
  SelfLoop,    // a loop of one clip: white disc
  Transition,  // an edge between clips (or frames): red diamond
  Highlight,   // a selected cell: cyan square
};
const char* toString(HeatmapMarkKind kind);

// How each kind of mark is drawn, shared by the figure writers and the GUI's heatmap view.
struct HeatmapMarkStyle {
  Rgb colour;
  float size = 10.0F;  // marker diameter in pixels
};
HeatmapMarkStyle heatmapMarkStyle(HeatmapMarkKind kind);

struct HeatmapMark {
  std::int64_t row = 0;
  std::int64_t col = 0;
  HeatmapMarkKind kind = HeatmapMarkKind::Transition;
};

struct HeatmapStyle {
  int width = 800;  // pixels (PNG) or points (SVG, PDF)
  int height = 700;
  std::string title;
  std::string rowAxisTitle = "frame i";  // vertical axis
  std::string colAxisTitle = "frame j";  // horizontal axis
  std::string legendTitle = "DistMotion";
  ColorMapKind colorMap = ColorMapKind::Viridis;
  // Fixed colour range (e.g. to compare figures); by default the finite values' range.
  std::optional<ValueRange> range;
  Rgb missingColour{150, 150, 150};  // NaN cells: pairs that are not candidates
  std::vector<HeatmapMark> marks;
  // Cell positions (fractions allowed) where a line crosses the cells on both axes: where one
  // clip of a corpus ends and the next begins.
  std::vector<double> boundaries;
  int maxDisplayCells = 2048;

  Status validate() const;
};

// Where the cells landed in the written figure, for tests and for tools that annotate it.
struct HeatmapLayout {
  // Rectangle of the cell area in figure units (pixels in PNG, points in SVG and PDF), origin
  // at the figure's top-left corner.
  double left = 0.0;
  double top = 0.0;
  double right = 0.0;
  double bottom = 0.0;
  ValueRange range;              // the colour range used
  std::int64_t displayRows = 0;  // cells after min-pooling
  std::int64_t displayCols = 0;
  std::int64_t poolRows = 1;  // matrix rows per displayed cell
  std::int64_t poolCols = 1;
  // Pixel centre of matrix cell (i, j) in the image.
  double pixelX(std::int64_t col) const;
  double pixelY(std::int64_t row) const;
  std::int64_t rows = 0;
  std::int64_t cols = 0;
};

// Writes the figure; the format follows the extension of `path` (.png, .svg, .pdf). `values`
// is row-major rows x cols (NaN = no value). The file appears complete or not at all.
Status writeHeatmap(std::span<const float> values, std::int64_t rows, std::int64_t cols,
                    const HeatmapStyle& style, const std::filesystem::path& path,
                    HeatmapLayout* layout = nullptr);

// Min-pooled copy for display: blocks of poolRows x poolCols cells, NaN ignored (a block of
// NaN only stays NaN). Returns the pooled values, row-major displayRows x displayCols.
std::vector<float> minPool(std::span<const float> values, std::int64_t rows, std::int64_t cols,
                           std::int64_t poolRows, std::int64_t poolCols);

}  // namespace segue::render
