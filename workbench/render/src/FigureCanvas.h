#pragma once
// The drawing surface 2-D figures are laid out on, with one backend per file kind (cairo for
// PNG and PDF, hand-written SVG): a figure is drawn once and looks the same in every format.
// Units are the figure's own: pixels in PNG, points in PDF and SVG; y grows downwards.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "segue/render/ColorMap.h"

namespace segue::render::detail {

struct FigurePoint {
  double x = 0.0;
  double y = 0.0;
};

struct FigureRect {
  double left = 0.0;
  double top = 0.0;
  double right = 0.0;
  double bottom = 0.0;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

struct Stroke {
  Rgb colour;
  double width = 1.0;
  bool dashed = false;
};

enum class TextAnchor : std::uint8_t { Start, Middle, End };

struct TextStyle {
  double size = 12.0;
  bool bold = false;
  TextAnchor anchor = TextAnchor::Start;
  bool vertical = false;  // turned 90 degrees anticlockwise: reads from bottom to top
  Rgb colour{0, 0, 0};
};

// The font every backend names, so that measured and drawn text agree.
inline constexpr const char* kFigureFontFamily = "DejaVu Sans";

class FigureCanvas {
 public:
  virtual ~FigureCanvas() = default;

  virtual void fillRect(const FigureRect& rect, Rgb fill) = 0;
  virtual void strokeRect(const FigureRect& rect, const Stroke& stroke) = 0;
  // An open line through the points (two points: a segment).
  virtual void polyline(std::span<const FigurePoint> points, const Stroke& stroke) = 0;
  // A closed shape, filled and outlined.
  virtual void polygon(std::span<const FigurePoint> points, Rgb fill, const Stroke& outline) = 0;
  virtual void circle(FigurePoint centre, double radius, Rgb fill, const Stroke& outline) = 0;
  // RGB cells (row-major, top row first) stretched over `rect`, each cell a sharp block.
  virtual void image(const FigureRect& rect, const std::vector<Rgb>& pixels, int columns,
                     int rows) = 0;
  // `at` is on the text's baseline, at its start, middle or end as `style.anchor` says.
  virtual void text(FigurePoint at, const std::string& text, const TextStyle& style) = 0;
  virtual double textWidth(const std::string& text, double size, bool bold) = 0;

  // Drawing outside `rect` is cut off until the matching popClip().
  virtual void pushClip(const FigureRect& rect) = 0;
  virtual void popClip() = 0;
  // Named groups (SVG class attributes, for readers of the file); no effect on pixels.
  virtual void beginGroup(const std::string& name) = 0;
  virtual void endGroup() = 0;

  void segment(FigurePoint a, FigurePoint b, const Stroke& stroke) {
    const FigurePoint points[] = {a, b};
    polyline(points, stroke);
  }
};

// Where to put a baseline so that text sits centred on `y` (cap height is ~0.73 em).
inline double baselineCentredOn(double y, double size) {
  return y + 0.36 * size;
}

}  // namespace segue::render::detail
