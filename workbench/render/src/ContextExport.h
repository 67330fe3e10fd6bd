#pragma once
// Writes a rendered 2D context view (charts, heatmaps) to PNG, SVG or PDF atomically: a
// temporary file beside the target is renamed over it once complete.

#include <filesystem>

#include "segue/render/Figure.h"
#include "segue/util/Status.h"

class vtkContextView;

namespace segue::render::detail {

Status exportContextView(vtkContextView& view, FigureFormat format,
                         const std::filesystem::path& path);

}  // namespace segue::render::detail
