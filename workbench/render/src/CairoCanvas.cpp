#include "CairoCanvas.h"

#include <cairo-pdf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

namespace segue::render::detail {

namespace {

cairo_status_t appendBytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void setColour(cairo_t* context, Rgb colour) {
  cairo_set_source_rgb(context, colour.r / 255.0, colour.g / 255.0, colour.b / 255.0);
}

void selectFont(cairo_t* context, double size, bool bold) {
  cairo_select_font_face(context, kFigureFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(context, size);
}

// Unhinted metrics: text measures the same on every surface, so layouts match across formats.
void useUnhintedMetrics(cairo_t* context) {
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(context, options);
  cairo_font_options_destroy(options);
}

double advanceOf(cairo_t* context, const std::string& text, double size, bool bold) {
  selectFont(context, size, bold);
  cairo_text_extents_t extents;
  cairo_text_extents(context, text.c_str(), &extents);
  return extents.x_advance;
}

// A cairo image of the cells; the caller destroys it.
cairo_surface_t* cellSurface(const std::vector<Rgb>& pixels, int columns, int rows) {
  cairo_surface_t* cells = cairo_image_surface_create(CAIRO_FORMAT_RGB24, columns, rows);
  if (cairo_surface_status(cells) != CAIRO_STATUS_SUCCESS) return cells;
  cairo_surface_flush(cells);
  unsigned char* data = cairo_image_surface_get_data(cells);
  const int stride = cairo_image_surface_get_stride(cells);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < columns; ++x) {
      const Rgb c = pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(columns) +
                           static_cast<std::size_t>(x)];
      // RGB24 is one native-endian 32-bit word per pixel, the top byte unused.
      const std::uint32_t word = (std::uint32_t{c.r} << 16U) | (std::uint32_t{c.g} << 8U) | c.b;
      std::memcpy(data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, &word, 4);
    }
  }
  cairo_surface_mark_dirty(cells);
  return cells;
}

}  // namespace

CairoCanvas::CairoCanvas(FigureFormat format, int width, int height) : format_(format) {
  if (format == FigureFormat::Pdf) {
    surface_ = cairo_pdf_surface_create_for_stream(&appendBytes, &bytes_, width, height);
    cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "Segue");
  } else {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  }
  context_ = cairo_create(surface_);
  useUnhintedMetrics(context_);
  cairo_set_line_join(context_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(context_, CAIRO_LINE_CAP_BUTT);
}

CairoCanvas::~CairoCanvas() {
  cairo_destroy(context_);
  cairo_surface_destroy(surface_);
}

double CairoCanvas::snapLine(double value, double width) const {
  if (format_ != FigureFormat::Png) return value;
  const bool odd = static_cast<long>(std::lround(width)) % 2 == 1;
  return odd ? std::floor(value) + 0.5 : std::round(value);
}

double CairoCanvas::snapEdge(double value) const {
  return format_ == FigureFormat::Png ? std::round(value) : value;
}

void CairoCanvas::stroke(const Stroke& stroke) {
  setColour(context_, stroke.colour);
  cairo_set_line_width(context_, stroke.width);
  if (stroke.dashed) {
    const double dashes[] = {6.0, 4.0};
    cairo_set_dash(context_, dashes, 2, 0.0);
  } else {
    cairo_set_dash(context_, nullptr, 0, 0.0);
  }
  cairo_stroke(context_);
}

void CairoCanvas::fillRect(const FigureRect& rect, Rgb fill) {
  const double left = snapEdge(rect.left);
  const double top = snapEdge(rect.top);
  cairo_rectangle(context_, left, top, snapEdge(rect.right) - left, snapEdge(rect.bottom) - top);
  setColour(context_, fill);
  cairo_fill(context_);
}

void CairoCanvas::strokeRect(const FigureRect& rect, const Stroke& outline) {
  const double left = snapLine(rect.left, outline.width);
  const double top = snapLine(rect.top, outline.width);
  cairo_rectangle(context_, left, top, snapLine(rect.right, outline.width) - left,
                  snapLine(rect.bottom, outline.width) - top);
  stroke(outline);
}

void CairoCanvas::polyline(std::span<const FigurePoint> points, const Stroke& line) {
  if (points.size() < 2) return;
  FigurePoint a = points[0];
  FigurePoint b = points[1];
  if (points.size() == 2 && (a.x == b.x || a.y == b.y)) {
    // Grid lines, axes and ticks: keep them on the pixel grid.
    a = {snapLine(a.x, line.width), snapLine(a.y, line.width)};
    b = {snapLine(b.x, line.width), snapLine(b.y, line.width)};
    cairo_move_to(context_, a.x, a.y);
    cairo_line_to(context_, b.x, b.y);
  } else {
    cairo_move_to(context_, a.x, a.y);
    for (std::size_t k = 1; k < points.size(); ++k)
      cairo_line_to(context_, points[k].x, points[k].y);
  }
  stroke(line);
}

void CairoCanvas::polygon(std::span<const FigurePoint> points, Rgb fill, const Stroke& outline) {
  if (points.empty()) return;
  cairo_move_to(context_, points[0].x, points[0].y);
  for (std::size_t k = 1; k < points.size(); ++k)
    cairo_line_to(context_, points[k].x, points[k].y);
  cairo_close_path(context_);
  setColour(context_, fill);
  cairo_fill_preserve(context_);
  stroke(outline);
}

void CairoCanvas::circle(FigurePoint centre, double radius, Rgb fill, const Stroke& outline) {
  cairo_new_sub_path(context_);
  cairo_arc(context_, centre.x, centre.y, radius, 0.0, 2.0 * std::numbers::pi);
  setColour(context_, fill);
  cairo_fill_preserve(context_);
  stroke(outline);
}

void CairoCanvas::image(const FigureRect& rect, const std::vector<Rgb>& pixels, int columns,
                        int rows) {
  cairo_surface_t* cells = cellSurface(pixels, columns, rows);
  if (cairo_surface_status(cells) == CAIRO_STATUS_SUCCESS) {
    cairo_save(context_);
    cairo_translate(context_, rect.left, rect.top);
    cairo_scale(context_, rect.width() / columns, rect.height() / rows);
    cairo_set_source_surface(context_, cells, 0.0, 0.0);
    // Cells are data: nearest neighbour, never smoothed into their neighbours.
    cairo_pattern_set_filter(cairo_get_source(context_), CAIRO_FILTER_NEAREST);
    cairo_rectangle(context_, 0.0, 0.0, columns, rows);
    cairo_fill(context_);
    cairo_restore(context_);
  }
  cairo_surface_destroy(cells);
}

void CairoCanvas::text(FigurePoint at, const std::string& text, const TextStyle& style) {
  if (text.empty()) return;
  cairo_save(context_);
  const double advance = advanceOf(context_, text, style.size, style.bold);
  const double shift = style.anchor == TextAnchor::Middle ? -advance / 2.0
                       : style.anchor == TextAnchor::End  ? -advance
                                                          : 0.0;
  cairo_translate(context_, at.x, at.y);
  if (style.vertical) cairo_rotate(context_, -std::numbers::pi / 2.0);
  cairo_move_to(context_, shift, 0.0);
  setColour(context_, style.colour);
  cairo_show_text(context_, text.c_str());
  cairo_restore(context_);
}

double CairoCanvas::textWidth(const std::string& text, double size, bool bold) {
  return advanceOf(context_, text, size, bold);
}

void CairoCanvas::pushClip(const FigureRect& rect) {
  cairo_save(context_);
  cairo_rectangle(context_, rect.left, rect.top, rect.width(), rect.height());
  cairo_clip(context_);
}

void CairoCanvas::popClip() {
  cairo_restore(context_);
}

Result<std::string> CairoCanvas::finish() {
  if (cairo_status(context_) != CAIRO_STATUS_SUCCESS) {
    return Status(StatusCode::IoError, std::string("cannot draw the figure: ") +
                                           cairo_status_to_string(cairo_status(context_)));
  }
  cairo_surface_flush(surface_);
  if (format_ == FigureFormat::Png) {
    cairo_surface_write_to_png_stream(surface_, &appendBytes, &bytes_);
  }
  cairo_surface_finish(surface_);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    return Status(StatusCode::IoError, std::string("cannot encode the figure: ") +
                                           cairo_status_to_string(cairo_surface_status(surface_)));
  }
  return std::move(bytes_);
}

CairoTextMeasure::CairoTextMeasure()
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1)),
      context_(cairo_create(surface_)) {
  useUnhintedMetrics(context_);
}

CairoTextMeasure::~CairoTextMeasure() {
  cairo_destroy(context_);
  cairo_surface_destroy(surface_);
}

double CairoTextMeasure::width(const std::string& text, double size, bool bold) {
  return advanceOf(context_, text, size, bold);
}

Result<std::string> encodePng(const std::vector<Rgb>& pixels, int columns, int rows) {
  cairo_surface_t* cells = cellSurface(pixels, columns, rows);
  std::string bytes;
  const cairo_status_t status = cairo_surface_status(cells) == CAIRO_STATUS_SUCCESS
                                    ? cairo_surface_write_to_png_stream(cells, &appendBytes, &bytes)
                                    : cairo_surface_status(cells);
  cairo_surface_destroy(cells);
  if (status != CAIRO_STATUS_SUCCESS) {
    return Status(StatusCode::IoError,
                  std::string("cannot encode an image: ") + cairo_status_to_string(status));
  }
  return bytes;
}

}  // namespace segue::render::detail
