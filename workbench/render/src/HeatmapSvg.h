#pragma once
// The SVG form of a heatmap. GL2PS here cannot embed images in SVG, so the figure is written
// directly: cells and colour bar as embedded PNG images, axes, ticks, text and marks as vector.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "segue/render/ColorMap.h"
#include "segue/render/Heatmap.h"
#include "segue/util/Status.h"

namespace segue::render {

// Fills layout.left/top/right/bottom. `shown` is the (possibly pooled) grid of layout.display*.
Status writeHeatmapSvg(std::span<const float> shown, HeatmapLayout& layout,
                       const HeatmapStyle& style, const ColorMap& map,
                       const std::filesystem::path& path);

// "Nice" tick values (1, 2, 5 x 10^k steps) covering [low, high], about `count` of them.
std::vector<double> niceTicks(double low, double high, int count);

// RGB image (row-major from the top row) as PNG bytes, base64-encoded for a data URI.
std::string pngBase64(const std::vector<Rgb>& pixels, int width, int height);

}  // namespace segue::render
