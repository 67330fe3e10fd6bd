#pragma once
// Writes a rendered 2D context view (charts, heatmaps) to PNG, SVG or PDF atomically: a
// temporary file beside the target is renamed over it once complete.

#include <filesystem>

#include "segue/render/Figure.h"
#include "segue/util/Status.h"

class vtkContextView;
class vtkRenderWindow;

namespace segue::render::detail {

Status exportContextView(vtkContextView& view, FigureFormat format,
                         const std::filesystem::path& path);

// The window's current back buffer as a PNG file.
Status writeWindowPng(vtkRenderWindow& window, const std::filesystem::path& path);

// A sibling path for writing before the rename: "<name>.<tag>-partial<ext>".
std::filesystem::path partialPathFor(const std::filesystem::path& path);
Status commitPartial(const std::filesystem::path& partial, const std::filesystem::path& path);

}  // namespace segue::render::detail
