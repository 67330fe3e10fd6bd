// Line plots and bar charts as figure files, drawn on a FigureCanvas (no OpenGL), laid out as
// the GUI's VTK charts are: title on top, axes left and bottom with a light grid, legend in
// the top-right corner of the plot area.
#include <algorithm>
#include <cmath>
#include <limits>

#include "FigureAxes.h"
#include "FigureFile.h"
#include "segue/render/Plot.h"

namespace segue::render {

double PlotLayout::pixelX(double x) const {
  return left + (x - xRange.low) / (xRange.high - xRange.low) * (right - left);
}

double PlotLayout::pixelY(double y) const {
  return bottom - (y - yRange.low) / (yRange.high - yRange.low) * (bottom - top);
}

namespace {

using detail::AxisMap;
using detail::AxisTick;
using detail::FigureCanvas;
using detail::FigurePoint;
using detail::FigureRect;
using detail::Stroke;

// Room each tick needs along an axis: x labels are wider than they are tall.
constexpr double kXTickSpacing = 80.0;
constexpr double kYTickSpacing = 35.0;
constexpr Rgb kMarkerColour{90, 90, 90};

// The plot area, its axes and their ticks, shared by line plots and bar charts.
struct ChartFrame {
  FigureRect area;
  PlotRange xRange;
  PlotRange yRange;
  std::vector<AxisTick> xTicks;
  std::vector<AxisTick> yTicks;

  AxisMap x() const {
    return {.low = xRange.low, .high = xRange.high, .from = area.left, .to = area.right};
  }
  AxisMap y() const {
    return {.low = yRange.low, .high = yRange.high, .from = area.bottom, .to = area.top};
  }
  PlotLayout layout() const {
    return {.left = area.left,
            .top = area.top,
            .right = area.right,
            .bottom = area.bottom,
            .xRange = xRange,
            .yRange = yRange};
  }
};

// The lowest and highest finite value, or none.
struct Extent {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  bool empty() const { return !(high >= low); }
};

PlotRange automaticRange(const Extent& extent, int tickCount) {
  if (extent.empty()) return {};
  const detail::NiceRange nice = detail::niceRange(extent.low, extent.high, tickCount);
  return {.low = nice.low, .high = nice.high};
}

// The vertical extent comes from the titles alone, so the y ticks (whose labels set the left
// margin) are known before the horizontal extent and the x ticks.
ChartFrame verticalFrame(FigureCanvas& canvas, const PlotStyle& style, const Extent& yData) {
  ChartFrame frame;
  frame.area.top = detail::topBand(style.title);
  frame.area.bottom =
      std::max(frame.area.top + 1.0, style.height - detail::bottomBand(style.xAxisTitle));
  const int count = detail::tickCountFor(frame.area.height(), kYTickSpacing);
  frame.yRange = style.yRange ? *style.yRange : automaticRange(yData, count);
  frame.yTicks = detail::numericTicks(frame.yRange.low, frame.yRange.high, count);
  frame.area.left = detail::leftBand(canvas, frame.yTicks, style.yAxisTitle);
  return frame;
}

void drawFrame(FigureCanvas& canvas, const ChartFrame& frame, const PlotStyle& style) {
  detail::drawBottomAxis(canvas, frame.area, frame.x(), frame.xTicks, style.xAxisTitle);
  detail::drawLeftAxis(canvas, frame.area, frame.y(), frame.yTicks, style.yAxisTitle);
}

// Each run of finite points is one polyline: a NaN y leaves a gap.
void drawSeries(FigureCanvas& canvas, const PlotSeries& series, const ChartFrame& frame,
                const Stroke& stroke) {
  const AxisMap x = frame.x();
  const AxisMap y = frame.y();
  std::vector<FigurePoint> run;
  auto flush = [&] {
    canvas.polyline(run, stroke);
    run.clear();
  };
  for (std::size_t i = 0; i < series.x.size(); ++i) {
    if (std::isfinite(series.y[i])) {
      run.push_back({x(series.x[i]), y(series.y[i])});
    } else {
      flush();
    }
  }
  flush();
}

void drawLinePlot(FigureCanvas& canvas, std::span<const PlotSeries> series, const PlotStyle& style,
                  PlotLayout& placed) {
  Extent xData;
  Extent yData;
  for (const PlotSeries& s : series) {
    for (const double v : s.x)
      xData.add(v);
    for (const double v : s.y)
      yData.add(v);
  }
  ChartFrame frame = verticalFrame(canvas, style, yData);
  // Room right of the plot for half the last x label: guessed, then checked once.
  auto placeX = [&](double right) {
    frame.area.right = std::max(frame.area.left + 1.0, right);
    const int count = detail::tickCountFor(frame.area.width(), kXTickSpacing);
    frame.xRange = style.xRange ? *style.xRange : automaticRange(xData, count);
    frame.xTicks = detail::numericTicks(frame.xRange.low, frame.xRange.high, count);
  };
  placeX(style.width - detail::kPad - 12.0);
  const AxisTick& last = frame.xTicks.back();
  const double overhang = frame.x()(last.value) +
                          canvas.textWidth(last.label, detail::kLabelSize, false) / 2.0 -
                          (style.width - 4.0);
  if (overhang > 0.0) placeX(frame.area.right - overhang);

  detail::drawBackground(canvas, style.width, style.height);
  detail::drawGrid(canvas, frame.area, frame.x(), frame.xTicks, frame.y(), frame.yTicks);
  std::vector<detail::LegendEntry> legend;
  canvas.pushClip(frame.area);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Rgb colour = series[k].colour.value_or(categoricalColour(static_cast<int>(k)));
    const double width = std::max(0.0, static_cast<double>(series[k].lineWidth));
    canvas.beginGroup("series");
    drawSeries(canvas, series[k], frame, {.colour = colour, .width = width});
    canvas.endGroup();
    legend.push_back({.name = series[k].name, .colour = colour, .lineWidth = width});
  }
  const AxisMap x = frame.x();
  for (const double m : style.markersX) {
    canvas.segment({x(m), frame.area.top}, {x(m), frame.area.bottom},
                   {.colour = kMarkerColour, .width = 1.0, .dashed = true});
  }
  canvas.popClip();
  drawFrame(canvas, frame, style);
  if (style.showLegend) detail::drawLegend(canvas, frame.area, legend);
  detail::drawTitle(canvas, style.width, style.title);
  placed = frame.layout();
}

// Bars grow from zero; room above the tallest is left for the legend.
PlotRange barValueRange(const BarChartData& data) {
  Extent values;
  for (const BarSeries& s : data.series) {
    for (const double v : s.values)
      values.add(v);
  }
  if (values.empty()) return {};
  const double low = std::min(0.0, values.low * 1.25);
  const double high = values.high > 0.0 ? values.high * 1.25 : 0.0;
  return high > low ? PlotRange{.low = low, .high = high} : PlotRange{};
}

void drawBarChart(FigureCanvas& canvas, const BarChartData& data, const PlotStyle& style,
                  PlotLayout& placed) {
  Extent unused;
  PlotStyle ranged = style;
  if (!ranged.yRange) ranged.yRange = barValueRange(data);
  ChartFrame frame = verticalFrame(canvas, ranged, unused);
  frame.area.right = std::max(frame.area.left + 1.0, style.width - detail::kPad);
  // Category c is centred on x = c; its group of bars fills 0.8 of the spacing.
  const auto categories = static_cast<double>(data.categories.size());
  frame.xRange = {.low = -0.6, .high = categories - 0.4};
  for (std::size_t c = 0; c < data.categories.size(); ++c)
    frame.xTicks.push_back({.value = static_cast<double>(c), .label = data.categories[c]});

  detail::drawBackground(canvas, style.width, style.height);
  detail::drawGrid(canvas, frame.area, frame.x(), frame.xTicks, frame.y(), frame.yTicks);
  const AxisMap x = frame.x();
  const AxisMap y = frame.y();
  const double barWidth = 0.8 / static_cast<double>(data.series.size());
  const Stroke outline{.colour = detail::kInk, .width = 1.0};
  std::vector<detail::LegendEntry> legend;
  canvas.pushClip(frame.area);
  for (std::size_t k = 0; k < data.series.size(); ++k) {
    const BarSeries& s = data.series[k];
    const Rgb colour = s.colour.value_or(categoricalColour(static_cast<int>(k)));
    canvas.beginGroup("series");
    for (std::size_t c = 0; c < s.values.size(); ++c) {
      const double v = s.values[c];
      if (!std::isfinite(v)) continue;
      const double start = static_cast<double>(c) - 0.4 + static_cast<double>(k) * barWidth;
      const FigureRect bar{.left = x(start),
                           .top = y(std::max(v, 0.0)),
                           .right = x(start + barWidth),
                           .bottom = y(std::min(v, 0.0))};
      canvas.fillRect(bar, colour);
      canvas.strokeRect(bar, outline);
    }
    canvas.endGroup();
    legend.push_back({.name = s.name, .colour = colour, .filled = true});
  }
  canvas.popClip();
  drawFrame(canvas, frame, style);
  if (style.showLegend) detail::drawLegend(canvas, frame.area, legend);
  detail::drawTitle(canvas, style.width, style.title);
  placed = frame.layout();
}

}  // namespace

Status writeLinePlot(std::span<const PlotSeries> series, const PlotStyle& style,
                     const std::filesystem::path& path, PlotLayout* layout) {
  SEGUE_RETURN_IF_ERROR(validateSeries(series));
  if (Status valid = style.validate(); !valid) return valid.within({.file = path.string()});
  PlotLayout placed;
  SEGUE_RETURN_IF_ERROR(detail::writeFigureFile(
      path, style.width, style.height,
      [&](FigureCanvas& canvas) { drawLinePlot(canvas, series, style, placed); }));
  if (layout != nullptr) *layout = placed;
  return Status::ok();
}

Status writeBarChart(const BarChartData& data, const PlotStyle& style,
                     const std::filesystem::path& path, PlotLayout* layout) {
  SEGUE_RETURN_IF_ERROR(data.validate());
  if (Status valid = style.validate(); !valid) return valid.within({.file = path.string()});
  PlotLayout placed;
  SEGUE_RETURN_IF_ERROR(detail::writeFigureFile(
      path, style.width, style.height,
      [&](FigureCanvas& canvas) { drawBarChart(canvas, data, style, placed); }));
  if (layout != nullptr) *layout = placed;
  return Status::ok();
}

}  // namespace segue::render
