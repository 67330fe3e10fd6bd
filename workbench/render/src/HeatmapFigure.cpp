#include "HeatmapFigure.h"

#include <algorithm>
#include <cmath>

#include "FigureAxes.h"

namespace segue::render::detail {

namespace {

constexpr double kBarWidth = 20.0;
constexpr double kBarGap = 10.0;  // between the cells and the colour bar
constexpr double kBarSteps = 256.0;
constexpr double kTickSpacingX = 80.0;
constexpr double kTickSpacingY = 35.0;
constexpr double kBarLabelGap = 3.0;

// Axes count frames: never more ticks than cells, so steps stay whole frames.
std::vector<AxisTick> indexTicks(std::int64_t cells, double length, double spacing) {
  const auto count = static_cast<int>(
      std::min<std::int64_t>(tickCountFor(length, spacing), std::max<std::int64_t>(cells, 1)));
  return numericTicks(0.0, static_cast<double>(cells), count);
}

std::vector<AxisTick> colourTicks(const ValueRange& range, double length) {
  return numericTicks(range.low, range.high, tickCountFor(length, kTickSpacingY));
}

// Width right of the cells: gap, bar, its ticks and labels, its turned title.
double rightBand(FigureCanvas& canvas, std::span<const AxisTick> ticks, const std::string& title) {
  double widest = 0.0;
  for (const AxisTick& tick : ticks)
    widest = std::max(widest, canvas.textWidth(tick.label, kLabelSize, false));
  const double titleWidth = title.empty() ? 0.0 : kAxisTitleSize + 8.0;
  return kBarGap + kBarWidth + kTickLength + kBarLabelGap + widest + titleWidth + kPad;
}

void drawCells(FigureCanvas& canvas, std::span<const float> shown, const HeatmapLayout& layout,
               const HeatmapStyle& style, const ColorMap& map) {
  const auto columns = static_cast<int>(layout.displayCols);
  const auto rows = static_cast<int>(layout.displayRows);
  std::vector<Rgb> colours(shown.size());
  colourise(shown, layout.range, map, style.missingColour, colours);
  // Row 0 is drawn at the bottom, so the image's top row is the last matrix row.
  std::vector<Rgb> flipped(colours.size());
  for (int r = 0; r < rows; ++r) {
    std::copy_n(colours.begin() + static_cast<std::ptrdiff_t>(r) * columns, columns,
                flipped.begin() + static_cast<std::ptrdiff_t>(rows - 1 - r) * columns);
  }
  canvas.image(
      {.left = layout.left, .top = layout.top, .right = layout.right, .bottom = layout.bottom},
      flipped, columns, rows);
}

void drawColourBar(FigureCanvas& canvas, const HeatmapLayout& layout, const HeatmapStyle& style,
                   const ColorMap& map, std::span<const AxisTick> ticks) {
  const FigureRect bar{.left = layout.right + kBarGap,
                       .top = layout.top,
                       .right = layout.right + kBarGap + kBarWidth,
                       .bottom = layout.bottom};
  std::vector<Rgb> steps(static_cast<std::size_t>(kBarSteps));
  for (std::size_t k = 0; k < steps.size(); ++k)
    steps[k] = map.at((kBarSteps - 1.0 - static_cast<double>(k)) / (kBarSteps - 1.0));
  canvas.image(bar, steps, 1, static_cast<int>(kBarSteps));
  const Stroke ink{.colour = kInk, .width = 1.0};
  canvas.strokeRect(bar, ink);
  double labelsRight = bar.right + kTickLength + kBarLabelGap;
  for (const AxisTick& tick : ticks) {
    const double y =
        bar.bottom - std::clamp(layout.range.normalise(tick.value), 0.0, 1.0) * bar.height();
    canvas.segment({bar.right, y}, {bar.right + kTickLength, y}, ink);
    const FigurePoint at{bar.right + kTickLength + kBarLabelGap, baselineCentredOn(y, kLabelSize)};
    canvas.text(at, tick.label, {.size = kLabelSize});
    labelsRight = std::max(labelsRight, at.x + canvas.textWidth(tick.label, kLabelSize, false));
  }
  // Turned text: the glyphs lie left of the baseline, one cap height wide.
  canvas.text(
      {labelsRight + 8.0 + 0.73 * kAxisTitleSize, (bar.top + bar.bottom) / 2.0}, style.legendTitle,
      {.size = kAxisTitleSize, .bold = true, .anchor = TextAnchor::Middle, .vertical = true});
}

void drawMarks(FigureCanvas& canvas, const HeatmapLayout& layout, const HeatmapStyle& style) {
  // A dark outline keeps every mark visible on light and dark cells alike.
  const Stroke outline{.colour = kInk, .width = 1.5};
  for (const HeatmapMark& mark : style.marks) {
    const double x = layout.pixelX(mark.col);
    const double y = layout.pixelY(mark.row);
    const HeatmapMarkStyle markStyle = heatmapMarkStyle(mark.kind);
    const double r = markStyle.size / 2.0;
    canvas.beginGroup(toString(mark.kind));
    switch (mark.kind) {
      case HeatmapMarkKind::SelfLoop:
        canvas.circle({x, y}, r, markStyle.colour, outline);
        break;
      case HeatmapMarkKind::Transition: {
        const FigurePoint diamond[] = {{x, y - r}, {x + r, y}, {x, y + r}, {x - r, y}};
        canvas.polygon(diamond, markStyle.colour, outline);
        break;
      }
      case HeatmapMarkKind::Highlight: {
        const FigurePoint square[] = {
            {x - r, y - r}, {x + r, y - r}, {x + r, y + r}, {x - r, y + r}};
        canvas.polygon(square, markStyle.colour, outline);
        break;
      }
    }
    canvas.endGroup();
  }
}

// Lines across the cells at the given cell positions on both axes (the boundaries between the
// clips of a corpus), light with a dark edge so they read on every colour.
void drawBoundaries(FigureCanvas& canvas, const HeatmapLayout& layout, const HeatmapStyle& style) {
  if (style.boundaries.empty()) return;
  canvas.beginGroup("boundaries");
  const Stroke line{.colour = {255, 255, 255}, .width = 0.6};
  for (const double at : style.boundaries) {
    if (at > 0.0 && at < static_cast<double>(layout.cols)) {
      const double x =
          layout.left + at / static_cast<double>(layout.cols) * (layout.right - layout.left);
      canvas.segment({x, layout.top}, {x, layout.bottom}, line);
    }
    if (at > 0.0 && at < static_cast<double>(layout.rows)) {
      const double y =
          layout.bottom - at / static_cast<double>(layout.rows) * (layout.bottom - layout.top);
      canvas.segment({layout.left, y}, {layout.right, y}, line);
    }
  }
  canvas.endGroup();
}

}  // namespace

void drawHeatmap(FigureCanvas& canvas, std::span<const float> shown, HeatmapLayout& layout,
                 const HeatmapStyle& style, const ColorMap& map) {
  const auto width = static_cast<double>(style.width);
  const auto height = static_cast<double>(style.height);
  layout.top = topBand(style.title);
  layout.bottom = std::max(layout.top + 1.0, height - bottomBand(style.colAxisTitle));
  const std::vector<AxisTick> rowTicks =
      indexTicks(layout.rows, layout.bottom - layout.top, kTickSpacingY);
  const std::vector<AxisTick> barTicks = colourTicks(layout.range, layout.bottom - layout.top);
  layout.left = leftBand(canvas, rowTicks, style.rowAxisTitle);
  layout.right =
      std::max(layout.left + 1.0, width - rightBand(canvas, barTicks, style.legendTitle));
  const std::vector<AxisTick> colTicks =
      indexTicks(layout.cols, layout.right - layout.left, kTickSpacingX);

  const FigureRect area{
      .left = layout.left, .top = layout.top, .right = layout.right, .bottom = layout.bottom};
  const AxisMap x{
      .low = 0.0, .high = static_cast<double>(layout.cols), .from = area.left, .to = area.right};
  const AxisMap y{
      .low = 0.0, .high = static_cast<double>(layout.rows), .from = area.bottom, .to = area.top};
  drawBackground(canvas, width, height);
  drawTitle(canvas, width, style.title);
  drawCells(canvas, shown, layout, style, map);
  drawBoundaries(canvas, layout, style);
  drawBottomAxis(canvas, area, x, colTicks, style.colAxisTitle);
  drawLeftAxis(canvas, area, y, rowTicks, style.rowAxisTitle);
  drawColourBar(canvas, layout, style, map, barTicks);
  drawMarks(canvas, layout, style);
}

}  // namespace segue::render::detail
