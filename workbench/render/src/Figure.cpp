#include "segue/render/Figure.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <string>

namespace segue::render {

const char* toString(FigureFormat format) {
  switch (format) {
    case FigureFormat::Png:
      return "PNG";
    case FigureFormat::Svg:
      return "SVG";
    case FigureFormat::Pdf:
      return "PDF";
  }
  return "?";
}

Result<FigureFormat> figureFormatFor(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".png") return FigureFormat::Png;
  if (extension == ".svg") return FigureFormat::Svg;
  if (extension == ".pdf") return FigureFormat::Pdf;
  return Status(
      StatusCode::InvalidArgument,
      "unknown figure format '" + path.extension().string() + "': expected .png, .svg or .pdf",
      {.file = path.string()});
}

Status checkDisplayAvailable() {
  const char* display = std::getenv("DISPLAY");
  if (display != nullptr && display[0] != '\0') return Status::ok();
  return Status(StatusCode::Unsupported,
                "no X display for OpenGL rendering: run under xvfb-run -a -s \"-screen 0 "
                "1280x1024x24\" (or set DISPLAY)");
}

}  // namespace segue::render
