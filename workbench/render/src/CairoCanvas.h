#pragma once
// The cairo backend of FigureCanvas: PNG (an image surface, in pixels) and PDF (a page in
// points, text kept as text). No OpenGL and no display are involved.

#include <cairo.h>

#include <string>
#include <vector>

#include "FigureCanvas.h"
#include "segue/render/Figure.h"
#include "segue/util/Status.h"

namespace segue::render::detail {

class CairoCanvas final : public FigureCanvas {
 public:
  // format is Png or Pdf; width x height in pixels (PNG) or points (PDF).
  CairoCanvas(FigureFormat format, int width, int height);
  ~CairoCanvas() override;
  CairoCanvas(const CairoCanvas&) = delete;
  CairoCanvas& operator=(const CairoCanvas&) = delete;

  void fillRect(const FigureRect& rect, Rgb fill) override;
  void strokeRect(const FigureRect& rect, const Stroke& stroke) override;
  void polyline(std::span<const FigurePoint> points, const Stroke& stroke) override;
  void polygon(std::span<const FigurePoint> points, Rgb fill, const Stroke& outline) override;
  void circle(FigurePoint centre, double radius, Rgb fill, const Stroke& outline) override;
  void image(const FigureRect& rect, const std::vector<Rgb>& pixels, int columns,
             int rows) override;
  void text(FigurePoint at, const std::string& text, const TextStyle& style) override;
  double textWidth(const std::string& text, double size, bool bold) override;
  void pushClip(const FigureRect& rect) override;
  void popClip() override;
  void beginGroup(const std::string&) override {}
  void endGroup() override {}

  // Ends drawing; the bytes of the PNG or PDF file, or why cairo could not make them.
  Result<std::string> finish();

 private:
  void stroke(const Stroke& stroke);
  // Axis-aligned edges on whole pixels in PNG, so 1-pixel lines stay sharp (no effect in PDF).
  double snapLine(double value, double width) const;
  double snapEdge(double value) const;

  FigureFormat format_;
  std::string bytes_;  // what the PDF surface has written so far
  cairo_surface_t* surface_ = nullptr;
  cairo_t* context_ = nullptr;
};

// Text widths as CairoCanvas draws them, for backends that write text without drawing it.
class CairoTextMeasure {
 public:
  CairoTextMeasure();
  ~CairoTextMeasure();
  CairoTextMeasure(const CairoTextMeasure&) = delete;
  CairoTextMeasure& operator=(const CairoTextMeasure&) = delete;
  double width(const std::string& text, double size, bool bold);

 private:
  cairo_surface_t* surface_ = nullptr;
  cairo_t* context_ = nullptr;
};

// RGB pixels (row-major, top row first) as the bytes of a PNG file.
Result<std::string> encodePng(const std::vector<Rgb>& pixels, int columns, int rows);

}  // namespace segue::render::detail
