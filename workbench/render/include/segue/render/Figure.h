#pragma once
// What every exported figure shares: the file format chosen by extension. Plots, bar charts and
// heatmaps are drawn without OpenGL; 3-D renders (scene frames, animation videos) go through
// VTK's OpenGL on X and check for a display first (under CI, run them inside xvfb-run).

#include <cstdint>
#include <filesystem>

#include "segue/util/Status.h"

namespace segue::render {

enum class FigureFormat : std::uint8_t { Png, Svg, Pdf };
const char* toString(FigureFormat format);

// .png, .svg or .pdf (any case); anything else is InvalidArgument naming the path.
Result<FigureFormat> figureFormatFor(const std::filesystem::path& path);

// Ok when an X display is available for offscreen OpenGL; otherwise a Status saying how to get
// one. The 3-D writers check this first, so a missing display is a message, never an abort.
Status checkDisplayAvailable();

}  // namespace segue::render
