#pragma once
// A rendered OpenGL window (3-D scenes, animation frames) saved as a PNG file, atomically.

#include <filesystem>

#include "segue/util/Status.h"

class vtkRenderWindow;

namespace segue::render::detail {

// The window's current back buffer as a PNG file.
Status writeWindowPng(vtkRenderWindow& window, const std::filesystem::path& path);

}  // namespace segue::render::detail
