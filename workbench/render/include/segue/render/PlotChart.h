#pragma once
// Fills a VTK chart with the plots of Plot.h, for views that own a chart (the GUI's plot
// panels render into their own window; the writers of Plot.h render offscreen).

#include <span>

#include "segue/render/Plot.h"

class vtkChartXY;

namespace segue::render {

// Removes the chart's plots and adds these; axes, title and legend follow `style`.
void populateLineChart(vtkChartXY& chart, std::span<const PlotSeries> series,
                       const PlotStyle& style);
void populateBarChart(vtkChartXY& chart, const BarChartData& data, const PlotStyle& style);

}  // namespace segue::render
