#include "segue/render/Heatmap.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "FigureFile.h"
#include "HeatmapFigure.h"
#include "segue/render/Figure.h"

namespace segue::render {

const char* toString(HeatmapMarkKind kind) {
  switch (kind) {
    case HeatmapMarkKind::SelfLoop:
      return "self-loop";
    case HeatmapMarkKind::Transition:
      return "transition";
    case HeatmapMarkKind::Highlight:
      return "highlight";
  }
  return "?";
}

HeatmapMarkStyle heatmapMarkStyle(HeatmapMarkKind kind) {
  switch (kind) {
    case HeatmapMarkKind::SelfLoop:
      return {.colour = {255, 255, 255}, .size = 12.0F};
    case HeatmapMarkKind::Transition:
      return {.colour = {255, 40, 40}, .size = 16.0F};
    case HeatmapMarkKind::Highlight:
      return {.colour = {0, 220, 255}, .size = 14.0F};
  }
  return {};
}

Status HeatmapStyle::validate() const {
  if (width < 64 || height < 64 || width > 16384 || height > 16384) {
    return Status(StatusCode::InvalidArgument, "heatmap size " + std::to_string(width) + "x" +
                                                   std::to_string(height) +
                                                   " is outside 64..16384 pixels");
  }
  if (maxDisplayCells < 1) {
    return Status(StatusCode::InvalidArgument, "maxDisplayCells must be at least 1");
  }
  if (range && (!range->valid() || !std::isfinite(range->low) || !std::isfinite(range->high) ||
                range->high < range->low)) {
    return Status(StatusCode::InvalidArgument,
                  "the fixed colour range must be finite, low <= high");
  }
  return Status::ok();
}

double HeatmapLayout::pixelX(std::int64_t col) const {
  const double t = (static_cast<double>(col) + 0.5) / static_cast<double>(cols);
  return left + t * (right - left);
}

double HeatmapLayout::pixelY(std::int64_t row) const {
  const double t = (static_cast<double>(row) + 0.5) / static_cast<double>(rows);
  return bottom - t * (bottom - top);
}

std::vector<float> minPool(std::span<const float> values, std::int64_t rows, std::int64_t cols,
                           std::int64_t poolRows, std::int64_t poolCols) {
  const std::int64_t outRows = (rows + poolRows - 1) / poolRows;
  const std::int64_t outCols = (cols + poolCols - 1) / poolCols;
  std::vector<float> pooled(static_cast<std::size_t>(outRows * outCols),
                            std::numeric_limits<float>::quiet_NaN());
  for (std::int64_t i = 0; i < rows; ++i) {
    float* out = pooled.data() + (i / poolRows) * outCols;
    const float* in = values.data() + i * cols;
    for (std::int64_t j = 0; j < cols; ++j) {
      const float v = in[j];
      float& cell = out[j / poolCols];
      // NaN compares false: a finite value replaces NaN and a larger value.
      if (std::isfinite(v) && !(cell <= v)) cell = v;
    }
  }
  return pooled;
}

namespace {

Status validateMatrix(std::span<const float> values, std::int64_t rows, std::int64_t cols,
                      const std::filesystem::path& path) {
  if (rows <= 0 || cols <= 0) {
    return Status(StatusCode::InvalidArgument,
                  "heatmap of " + std::to_string(rows) + "x" + std::to_string(cols) +
                      " cells: expected at least one row and one column",
                  {.file = path.string()});
  }
  if (static_cast<std::uint64_t>(rows) * static_cast<std::uint64_t>(cols) != values.size()) {
    return Status(StatusCode::InvalidArgument,
                  "heatmap of " + std::to_string(rows) + "x" + std::to_string(cols) +
                      " cells given " + std::to_string(values.size()) + " values",
                  {.file = path.string()});
  }
  return Status::ok();
}

}  // namespace

Status writeHeatmap(std::span<const float> values, std::int64_t rows, std::int64_t cols,
                    const HeatmapStyle& style, const std::filesystem::path& path,
                    HeatmapLayout* layout) {
  SEGUE_RETURN_IF_ERROR(validateMatrix(values, rows, cols, path));
  if (Status valid = style.validate(); !valid) return valid.within({.file = path.string()});
  const Result<FigureFormat> format = figureFormatFor(path);
  if (!format) return format.status();

  HeatmapLayout placed;
  placed.rows = rows;
  placed.cols = cols;
  placed.range = style.range ? *style.range : finiteRange(values);
  if (!placed.range.valid()) placed.range = {.low = 0.0, .high = 1.0, .hasValues = true};
  placed.poolRows =
      std::max<std::int64_t>(1, (rows + style.maxDisplayCells - 1) / style.maxDisplayCells);
  placed.poolCols =
      std::max<std::int64_t>(1, (cols + style.maxDisplayCells - 1) / style.maxDisplayCells);
  std::vector<float> pooled;
  std::span<const float> shown = values;
  if (placed.poolRows > 1 || placed.poolCols > 1) {
    pooled = minPool(values, rows, cols, placed.poolRows, placed.poolCols);
    shown = pooled;
  }
  placed.displayRows = (rows + placed.poolRows - 1) / placed.poolRows;
  placed.displayCols = (cols + placed.poolCols - 1) / placed.poolCols;
  const ColorMap map = ColorMap::of(style.colorMap);

  SEGUE_RETURN_IF_ERROR(
      detail::writeFigureFile(path, style.width, style.height, [&](detail::FigureCanvas& canvas) {
        detail::drawHeatmap(canvas, shown, placed, style, map);
      }));
  if (layout != nullptr) *layout = placed;
  return Status::ok();
}

}  // namespace segue::render
