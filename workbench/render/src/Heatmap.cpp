#include "segue/render/Heatmap.h"

#include <vtkAxis.h>
#include <vtkChartHistogram2D.h>
#include <vtkColorLegend.h>
#include <vtkColorTransferFunction.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ContextExport.h"
#include "HeatmapSvg.h"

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

vtkSmartPointer<vtkColorTransferFunction> transferFunction(const ColorMap& map,
                                                           const ValueRange& range, Rgb missing) {
  auto function = vtkSmartPointer<vtkColorTransferFunction>::New();
  const auto& stops = map.stops();
  const double span = range.high > range.low ? range.high - range.low : 1.0;
  for (std::size_t k = 0; k < stops.size(); ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(stops.size() - 1);
    function->AddRGBPoint(range.low + t * span, stops[k][0], stops[k][1], stops[k][2]);
  }
  function->SetNanColor(missing.r / 255.0, missing.g / 255.0, missing.b / 255.0);
  return function;
}

void addMarks(vtkChartXY& chart, const std::vector<HeatmapMark>& marks, HeatmapMarkKind kind) {
  vtkNew<vtkFloatArray> x;
  x->SetName("frame j");
  vtkNew<vtkFloatArray> y;
  y->SetName(toString(kind));
  for (const HeatmapMark& mark : marks) {
    if (mark.kind != kind) continue;
    x->InsertNextValue(static_cast<float>(mark.col) + 0.5F);
    y->InsertNextValue(static_cast<float>(mark.row) + 0.5F);
  }
  if (x->GetNumberOfTuples() == 0) return;
  vtkNew<vtkTable> table;
  table->AddColumn(x);
  table->AddColumn(y);
  const HeatmapMarkStyle style = heatmapMarkStyle(kind);
  const int marker = kind == HeatmapMarkKind::SelfLoop     ? vtkPlotPoints::CIRCLE
                     : kind == HeatmapMarkKind::Transition ? vtkPlotPoints::DIAMOND
                                                           : vtkPlotPoints::SQUARE;
  // A dark, larger marker underneath keeps every mark visible on light and dark cells alike.
  for (const bool outline : {true, false}) {
    auto* points = vtkPlotPoints::SafeDownCast(chart.AddPlot(vtkChart::POINTS));
    points->SetInputData(table, 0, 1);
    if (outline) {
      points->SetColor(0, 0, 0, 255);
    } else {
      points->SetColor(style.colour.r, style.colour.g, style.colour.b, 255);
    }
    points->SetMarkerStyle(marker);
    points->SetMarkerSize(outline ? style.size + 5.0F : style.size);
    points->SetWidth(outline ? 5.0F : 2.5F);
  }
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

  if (*format == FigureFormat::Svg) {
    SEGUE_RETURN_IF_ERROR(writeHeatmapSvg(shown, placed, style, map, path));
    if (layout != nullptr) *layout = placed;
    return Status::ok();
  }
  SEGUE_RETURN_IF_ERROR(checkDisplayAvailable());

  vtkNew<vtkContextView> view;
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(style.width, style.height);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkChartHistogram2D> chart;
  view->GetScene()->AddItem(chart);

  // The image grid: x = column, y = row, spacing = pool size so axes read matrix indices.
  vtkNew<vtkImageData> image;
  image->SetDimensions(static_cast<int>(placed.displayCols), static_cast<int>(placed.displayRows),
                       1);
  image->SetSpacing(static_cast<double>(placed.poolCols), static_cast<double>(placed.poolRows),
                    1.0);
  image->AllocateScalars(VTK_FLOAT, 1);
  std::copy(shown.begin(), shown.end(), static_cast<float*>(image->GetScalarPointer()));
  chart->SetInputData(image);
  chart->SetTransferFunction(transferFunction(map, placed.range, style.missingColour));

  for (const auto kind :
       {HeatmapMarkKind::SelfLoop, HeatmapMarkKind::Transition, HeatmapMarkKind::Highlight}) {
    addMarks(*chart, style.marks, kind);
  }
  chart->SetTitle(style.title);
  chart->GetTitleProperties()->SetFontSize(16);
  vtkAxis* xAxis = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* yAxis = chart->GetAxis(vtkAxis::LEFT);
  xAxis->SetTitle(style.colAxisTitle);
  yAxis->SetTitle(style.rowAxisTitle);
  xAxis->SetBehavior(vtkAxis::FIXED);
  yAxis->SetBehavior(vtkAxis::FIXED);
  xAxis->SetRange(0.0, static_cast<double>(cols));
  yAxis->SetRange(0.0, static_cast<double>(rows));
  if (auto* legend = vtkColorLegend::SafeDownCast(chart->GetLegend())) {
    legend->SetTitle(style.legendTitle);
  }
  view->GetRenderWindow()->Render();

  // Axis end points are in scene coordinates (origin bottom-left); images count rows down.
  const double height = static_cast<double>(style.height);
  placed.left = xAxis->GetPoint1()[0];
  placed.right = xAxis->GetPoint2()[0];
  placed.bottom = height - yAxis->GetPoint1()[1];
  placed.top = height - yAxis->GetPoint2()[1];

  SEGUE_RETURN_IF_ERROR(detail::exportContextView(*view, *format, path));
  if (layout != nullptr) *layout = placed;
  return Status::ok();
}

}  // namespace segue::render
