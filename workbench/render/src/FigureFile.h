#pragma once
// A 2-D figure drawn once against FigureCanvas and written as PNG, SVG or PDF (by the path's
// extension) with no OpenGL, so figures need no display.

#include <filesystem>
#include <functional>

#include "FigureCanvas.h"
#include "segue/util/Status.h"

namespace segue::render::detail {

// width x height in pixels (PNG) or points (SVG, PDF). The file appears complete or not at all.
Status writeFigureFile(const std::filesystem::path& path, int width, int height,
                       const std::function<void(FigureCanvas&)>& draw);

}  // namespace segue::render::detail
