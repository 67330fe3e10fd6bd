#pragma once
// Line plots and grouped bar charts written as figures (PNG, SVG with text kept as text, PDF
// with text kept as text). Drawn without OpenGL: they need no display.
//
//   std::vector<render::PlotSeries> curves = {{.name = "sensor", .x = t, .y = accuracy}};
//   render::PlotStyle style{.title = "Fit accuracy", .xAxisTitle = "time (s)",
//                           .yAxisTitle = "mean distance (m)"};
//   Status written = render::writeLinePlot(curves, style, "accuracy.svg");
//
// The same charts fill a VTK chart in the GUI: see PlotChart.h.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "segue/render/ColorMap.h"
#include "segue/util/Status.h"

namespace segue::render {

// One named curve. x and y have equal length; NaN y leaves a gap.
struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  std::optional<Rgb> colour;  // default: categorical colour of the series' index
  float lineWidth = 2.0F;
};

struct PlotRange {
  double low = 0.0;
  double high = 1.0;
};

struct PlotStyle {
  int width = 800;  // pixels (PNG) or points (SVG, PDF)
  int height = 500;
  std::string title;
  std::string xAxisTitle;
  std::string yAxisTitle;
  bool showLegend = true;
  std::optional<PlotRange> xRange;  // default: fitted to the data
  std::optional<PlotRange> yRange;
  // Vertical marker lines (e.g. the current frame, a trigger time) at these x values.
  std::vector<double> markersX;

  Status validate() const;
};

// Grouped bars: one group per category (e.g. "Motion 1".."Motion 4"), one bar per series in
// each group (e.g. sensor / Holt filter / re-estimated), as in the motion-graph paper Fig. 4.
struct BarSeries {
  std::string name;
  std::vector<double> values;  // one per category
  std::optional<Rgb> colour;
};
struct BarChartData {
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  Status validate() const;
};

// Where the plot area landed in the written figure, for tests and for tools that annotate it.
struct PlotLayout {
  // Rectangle of the plot area in figure units (pixels or points), origin at the top-left.
  double left = 0.0;
  double top = 0.0;
  double right = 0.0;
  double bottom = 0.0;
  PlotRange xRange;  // the axis ranges drawn; a bar chart's categories sit at x = 0, 1, ...
  PlotRange yRange;
  double pixelX(double x) const;
  double pixelY(double y) const;
};

// The format follows the extension of `path` (.png, .svg, .pdf); line widths are in pixels or
// points alike. The file appears complete or not at all.
Status writeLinePlot(std::span<const PlotSeries> series, const PlotStyle& style,
                     const std::filesystem::path& path, PlotLayout* layout = nullptr);
Status writeBarChart(const BarChartData& data, const PlotStyle& style,
                     const std::filesystem::path& path, PlotLayout* layout = nullptr);

// Series must be non-empty, each with x.size() == y.size() and finite x.
Status validateSeries(std::span<const PlotSeries> series);

}  // namespace segue::render
