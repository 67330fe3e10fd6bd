#include "FigureFile.h"

#include "CairoCanvas.h"
#include "SvgCanvas.h"
#include "segue/render/Figure.h"
#include "segue/util/AtomicFile.h"

namespace segue::render::detail {

Status writeFigureFile(const std::filesystem::path& path, int width, int height,
                       const std::function<void(FigureCanvas&)>& draw) {
  const Result<FigureFormat> format = figureFormatFor(path);
  if (!format) return format.status();
  Result<std::string> bytes = std::string();
  if (*format == FigureFormat::Svg) {
    SvgCanvas canvas(width, height);
    draw(canvas);
    bytes = canvas.finish();
  } else {
    CairoCanvas canvas(*format, width, height);
    draw(canvas);
    bytes = canvas.finish();
  }
  if (!bytes) {
    Status failed = bytes.status();
    return failed.within({.file = path.string()});
  }
  return segue::writeFileAtomically(path, *bytes);
}

}  // namespace segue::render::detail
