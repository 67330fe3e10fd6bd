#pragma once
// A heatmap drawn on a FigureCanvas, the same in PNG, SVG and PDF: cells as one sharp image,
// axes in matrix indices, a colour bar with its title, and marks on chosen cells.

#include <span>

#include "FigureCanvas.h"
#include "segue/render/ColorMap.h"
#include "segue/render/Heatmap.h"

namespace segue::render::detail {

// Fills layout.left/top/right/bottom. `shown` is the (possibly pooled) grid of layout.display*.
void drawHeatmap(FigureCanvas& canvas, std::span<const float> shown, HeatmapLayout& layout,
                 const HeatmapStyle& style, const ColorMap& map);

}  // namespace segue::render::detail
