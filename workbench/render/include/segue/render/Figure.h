#pragma once
// What every exported figure shares: the file format chosen by extension, and the check that
// an OpenGL display is there (VTK renders through X: under CI, run inside xvfb-run).

#include <cstdint>
#include <filesystem>

#include "segue/util/Status.h"

namespace segue::render {

enum class FigureFormat : std::uint8_t { Png, Svg, Pdf };
const char* toString(FigureFormat format);

// .png, .svg or .pdf (any case); anything else is InvalidArgument naming the path.
Result<FigureFormat> figureFormatFor(const std::filesystem::path& path);

// Ok when an X display is available for offscreen OpenGL; otherwise a Status saying how to get
// one. Every writer checks this first, so a missing display is a message, never an abort.
Status checkDisplayAvailable();

}  // namespace segue::render
