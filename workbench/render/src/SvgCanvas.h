#pragma once
// The SVG backend of FigureCanvas, written by hand so that text stays <text> (searchable,
// editable; cairo's SVG surface turns glyphs into paths). Images are embedded PNG data URIs.

#include <sstream>
#include <string>
#include <vector>

#include "CairoCanvas.h"
#include "FigureCanvas.h"
#include "segue/util/Status.h"

namespace segue::render::detail {

class SvgCanvas final : public FigureCanvas {
 public:
  // The document is width x height points; one user unit is one point.
  SvgCanvas(int width, int height);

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
  void beginGroup(const std::string& name) override;
  void endGroup() override;

  // The whole document, or the first error met while drawing (an image that would not encode).
  Result<std::string> finish();

 private:
  std::ostringstream body_;
  int clips_ = 0;
  Status error_;
  CairoTextMeasure measure_;
};

// Bytes as base64 (RFC 4648, with padding), for data URIs.
std::string base64(const std::string& bytes);

}  // namespace segue::render::detail
