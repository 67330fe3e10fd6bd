// The VTK charts of the GUI's live plots (PlotChart.h) and the checks shared with the figure
// writers (PlotFigure.cpp).
#include "segue/render/Plot.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotBar.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "segue/render/PlotChart.h"

namespace segue::render {

namespace {
// Up to this many category names are written upright under their bars.
constexpr std::size_t kUprightCategories = 8;
}  // namespace

Status PlotStyle::validate() const {
  if (width < 64 || height < 64 || width > 16384 || height > 16384) {
    return Status(StatusCode::InvalidArgument, "plot size " + std::to_string(width) + "x" +
                                                   std::to_string(height) +
                                                   " is outside 64..16384 pixels");
  }
  for (const auto* range : {&xRange, &yRange}) {
    if (*range && !((*range)->high > (*range)->low)) {
      return Status(StatusCode::InvalidArgument, "a fixed axis range needs low < high");
    }
  }
  return Status::ok();
}

Status validateSeries(std::span<const PlotSeries> series) {
  if (series.empty())
    return Status(StatusCode::InvalidArgument, "a plot needs at least one series");
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size()) {
      return Status(StatusCode::InvalidArgument, "series '" + s.name + "' has " +
                                                     std::to_string(s.x.size()) + " x and " +
                                                     std::to_string(s.y.size()) + " y values");
    }
    if (std::any_of(s.x.begin(), s.x.end(), [](double v) { return !std::isfinite(v); })) {
      return Status(StatusCode::InvalidArgument, "series '" + s.name + "' has a non-finite x");
    }
  }
  return Status::ok();
}

Status BarChartData::validate() const {
  if (categories.empty() || series.empty()) {
    return Status(StatusCode::InvalidArgument, "a bar chart needs categories and series");
  }
  for (const BarSeries& s : series) {
    if (s.values.size() != categories.size()) {
      return Status(StatusCode::InvalidArgument,
                    "bar series '" + s.name + "' has " + std::to_string(s.values.size()) +
                        " values for " + std::to_string(categories.size()) + " categories");
    }
  }
  return Status::ok();
}

namespace {

void applyStyle(vtkChartXY& chart, const PlotStyle& style) {
  chart.SetTitle(style.title);
  chart.GetTitleProperties()->SetFontSize(16);
  chart.SetShowLegend(style.showLegend);
  chart.GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart.GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  vtkAxis* x = chart.GetAxis(vtkAxis::BOTTOM);
  vtkAxis* y = chart.GetAxis(vtkAxis::LEFT);
  x->SetTitle(style.xAxisTitle);
  y->SetTitle(style.yAxisTitle);
  x->SetBehavior(style.xRange ? vtkAxis::FIXED : vtkAxis::AUTO);
  y->SetBehavior(style.yRange ? vtkAxis::FIXED : vtkAxis::AUTO);
  if (style.xRange) x->SetRange(style.xRange->low, style.xRange->high);
  if (style.yRange) y->SetRange(style.yRange->low, style.yRange->high);
}

void setColour(vtkPlot& plot, Rgb colour) {
  plot.SetColor(colour.r, colour.g, colour.b, 255);
}

// Finite y extent over all series, for marker lines spanning the plot.
PlotRange yExtent(std::span<const PlotSeries> series, const PlotStyle& style) {
  if (style.yRange) return *style.yRange;
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const PlotSeries& s : series) {
    for (const double v : s.y) {
      if (!std::isfinite(v)) continue;
      low = std::min(low, v);
      high = std::max(high, v);
    }
  }
  if (!(high >= low)) return {};
  return {.low = low, .high = high};
}

}  // namespace

void populateLineChart(vtkChartXY& chart, std::span<const PlotSeries> series,
                       const PlotStyle& style) {
  chart.ClearPlots();
  for (std::size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> x;
    x->SetName((s.name + " x").c_str());
    vtkNew<vtkDoubleArray> y;
    y->SetName(s.name.c_str());
    x->SetNumberOfTuples(static_cast<vtkIdType>(s.x.size()));
    y->SetNumberOfTuples(static_cast<vtkIdType>(s.y.size()));
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x->SetValue(static_cast<vtkIdType>(i), s.x[i]);
      y->SetValue(static_cast<vtkIdType>(i), s.y[i]);
    }
    table->AddColumn(x);
    table->AddColumn(y);
    vtkPlot* line = chart.AddPlot(vtkChart::LINE);
    line->SetInputData(table, 0, 1);
    line->SetLabel(s.name);
    setColour(*line, s.colour.value_or(categoricalColour(static_cast<int>(k))));
    line->SetWidth(s.lineWidth);
  }
  const PlotRange extent = yExtent(series, style);
  for (const double m : style.markersX) {
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> x;
    x->SetName("marker x");
    vtkNew<vtkDoubleArray> y;
    y->SetName("marker");
    x->InsertNextValue(m);
    x->InsertNextValue(m);
    y->InsertNextValue(extent.low);
    y->InsertNextValue(extent.high);
    table->AddColumn(x);
    table->AddColumn(y);
    vtkPlot* line = chart.AddPlot(vtkChart::LINE);
    line->SetInputData(table, 0, 1);
    line->SetLegendVisibility(false);
    line->SetColor(90, 90, 90, 255);
    line->SetWidth(1.0F);
    line->GetPen()->SetLineType(vtkPen::DASH_LINE);
  }
  applyStyle(chart, style);
}

void populateBarChart(vtkChartXY& chart, const BarChartData& data, const PlotStyle& style) {
  chart.ClearPlots();
  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> position;
  position->SetName("category");
  for (std::size_t c = 0; c < data.categories.size(); ++c) {
    position->InsertNextValue(static_cast<double>(c));
  }
  table->AddColumn(position);
  for (const BarSeries& s : data.series) {
    vtkNew<vtkDoubleArray> values;
    values->SetName(s.name.c_str());
    for (const double v : s.values)
      values->InsertNextValue(v);
    table->AddColumn(values);
  }
  // One bar plot per series: vtkChartXY places bar plots of a chart side by side.
  for (std::size_t k = 0; k < data.series.size(); ++k) {
    vtkPlot* bars = chart.AddPlot(vtkChart::BAR);
    bars->SetInputData(table, 0, static_cast<vtkIdType>(k + 1));
    bars->SetLabel(data.series[k].name);
    setColour(*bars, data.series[k].colour.value_or(categoricalColour(static_cast<int>(k))));
  }
  chart.SetBarWidthFraction(0.8F);
  applyStyle(chart, style);
  vtkAxis* x = chart.GetAxis(vtkAxis::BOTTOM);
  vtkNew<vtkDoubleArray> ticks;
  vtkNew<vtkStringArray> labels;
  for (std::size_t c = 0; c < data.categories.size(); ++c) {
    ticks->InsertNextValue(static_cast<double>(c));
    labels->InsertNextValue(data.categories[c]);
  }
  x->SetCustomTickPositions(ticks, labels);
  if (data.categories.size() > kUprightCategories) {
    // Many names (the joints of a skeleton) overlap side by side: they stand on end instead.
    x->GetLabelProperties()->SetOrientation(90.0);
    x->GetLabelProperties()->SetJustificationToRight();
    x->GetLabelProperties()->SetVerticalJustificationToCentered();
  }
  x->SetBehavior(vtkAxis::FIXED);
  x->SetRange(-0.6, static_cast<double>(data.categories.size()) - 0.4);
  if (!style.yRange) {
    // Bars grow from zero; leave room above the tallest for the legend.
    double high = 0.0;
    for (const BarSeries& s : data.series) {
      for (const double v : s.values) {
        if (std::isfinite(v)) high = std::max(high, v);
      }
    }
    vtkAxis* y = chart.GetAxis(vtkAxis::LEFT);
    y->SetBehavior(vtkAxis::FIXED);
    y->SetRange(0.0, high > 0.0 ? high * 1.25 : 1.0);
  }
}

}  // namespace segue::render
