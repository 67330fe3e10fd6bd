#include "SvgCanvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "segue/util/XmlText.h"

namespace segue::render::detail {

namespace {

// Coordinates to 1/100 of a unit: finer than any output device, and short files.
std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  std::string out = text;
  if (out.find('.') != std::string::npos) {
    out.erase(out.find_last_not_of('0') + 1);
    if (out.back() == '.') out.pop_back();
  }
  return out == "-0" ? "0" : out;
}

std::string hex(Rgb c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c.r, c.g, c.b);
  return text;
}

std::string strokeAttributes(const Stroke& stroke) {
  std::string out =
      " stroke=\"" + hex(stroke.colour) + "\" stroke-width=\"" + number(stroke.width) + "\"";
  if (stroke.dashed) out += " stroke-dasharray=\"6,4\"";
  return out;
}

std::string pointList(std::span<const FigurePoint> points) {
  std::string out;
  for (const FigurePoint& p : points) {
    if (!out.empty()) out += ' ';
    out += number(p.x) + ',' + number(p.y);
  }
  return out;
}

std::string rectAttributes(const FigureRect& rect) {
  return "x=\"" + number(rect.left) + "\" y=\"" + number(rect.top) + "\" width=\"" +
         number(rect.width()) + "\" height=\"" + number(rect.height()) + "\"";
}

// Image pixels per cell: about one per unit of the drawn size, the image at most 2048 wide.
int blockSize(double length, int cells) {
  constexpr int kMaxImageSide = 2048;
  const int wanted = static_cast<int>(std::ceil(length / cells));
  return std::clamp(std::min(wanted, kMaxImageSide / cells), 1, 64);
}

std::vector<Rgb> blocksOf(const std::vector<Rgb>& pixels, int columns, int rows, int across,
                          int down) {
  std::vector<Rgb> out;
  out.reserve(pixels.size() * static_cast<std::size_t>(across * down));
  for (int y = 0; y < rows; ++y) {
    for (int copy = 0; copy < down; ++copy) {
      for (int x = 0; x < columns; ++x)
        out.insert(out.end(), static_cast<std::size_t>(across),
                   pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(columns) +
                          static_cast<std::size_t>(x)]);
    }
  }
  return out;
}

}  // namespace

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string encoded;
  const std::size_t size = bytes.size();
  encoded.reserve((size / 3 + 1) * 4);
  for (std::size_t k = 0; k < size; k += 3) {
    const unsigned b0 = static_cast<unsigned char>(bytes[k]);
    const unsigned b1 = k + 1 < size ? static_cast<unsigned char>(bytes[k + 1]) : 0U;
    const unsigned b2 = k + 2 < size ? static_cast<unsigned char>(bytes[k + 2]) : 0U;
    const unsigned triple = (b0 << 16U) | (b1 << 8U) | b2;
    encoded.push_back(kAlphabet[(triple >> 18U) & 63U]);
    encoded.push_back(kAlphabet[(triple >> 12U) & 63U]);
    encoded.push_back(k + 1 < size ? kAlphabet[(triple >> 6U) & 63U] : '=');
    encoded.push_back(k + 2 < size ? kAlphabet[triple & 63U] : '=');
  }
  return encoded;
}

SvgCanvas::SvgCanvas(int width, int height) {
  body_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" "
        << "xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"" << width << "pt\" height=\""
        << height << "pt\" viewBox=\"0 0 " << width << ' ' << height << "\" font-family=\""
        << kFigureFontFamily << ", Helvetica, Arial, sans-serif\">\n";
}

void SvgCanvas::fillRect(const FigureRect& rect, Rgb fill) {
  body_ << "<rect " << rectAttributes(rect) << " fill=\"" << hex(fill) << "\"/>\n";
}

void SvgCanvas::strokeRect(const FigureRect& rect, const Stroke& stroke) {
  body_ << "<rect " << rectAttributes(rect) << " fill=\"none\"" << strokeAttributes(stroke)
        << "/>\n";
}

void SvgCanvas::polyline(std::span<const FigurePoint> points, const Stroke& stroke) {
  if (points.size() < 2) return;
  body_ << "<polyline points=\"" << pointList(points) << "\" fill=\"none\""
        << strokeAttributes(stroke) << " stroke-linejoin=\"round\"/>\n";
}

void SvgCanvas::polygon(std::span<const FigurePoint> points, Rgb fill, const Stroke& outline) {
  body_ << "<polygon points=\"" << pointList(points) << "\" fill=\"" << hex(fill) << "\""
        << strokeAttributes(outline) << "/>\n";
}

void SvgCanvas::circle(FigurePoint centre, double radius, Rgb fill, const Stroke& outline) {
  body_ << "<circle cx=\"" << number(centre.x) << "\" cy=\"" << number(centre.y) << "\" r=\""
        << number(radius) << "\" fill=\"" << hex(fill) << "\"" << strokeAttributes(outline)
        << "/>\n";
}

void SvgCanvas::image(const FigureRect& rect, const std::vector<Rgb>& pixels, int columns,
                      int rows) {
  // Viewers that ignore image-rendering (librsvg, some PDF converters) smooth images when they
  // stretch them: blocks of whole pixels per cell keep the cells sharp there too.
  const int across = blockSize(rect.width(), columns);
  const int down = blockSize(rect.height(), rows);
  const Result<std::string> png =
      across == 1 && down == 1
          ? encodePng(pixels, columns, rows)
          : encodePng(blocksOf(pixels, columns, rows, across, down), columns * across, rows * down);
  if (!png) {
    if (error_.isOk()) error_ = png.status();
    return;
  }
  // pixelated: viewers must not blur cells into their neighbours.
  body_ << "<image " << rectAttributes(rect)
        << " preserveAspectRatio=\"none\" image-rendering=\"optimizeSpeed\" "
        << "style=\"image-rendering:pixelated\" "
        << "xlink:href=\"data:image/png;base64," << base64(*png) << "\"/>\n";
}

void SvgCanvas::text(FigurePoint at, const std::string& text, const TextStyle& style) {
  if (text.empty()) return;
  body_ << "<text x=\"" << number(at.x) << "\" y=\"" << number(at.y) << "\" font-size=\""
        << number(style.size) << "\"";
  if (style.anchor == TextAnchor::Middle) body_ << " text-anchor=\"middle\"";
  if (style.anchor == TextAnchor::End) body_ << " text-anchor=\"end\"";
  if (style.bold) body_ << " font-weight=\"bold\"";
  if (style.colour != Rgb{0, 0, 0}) body_ << " fill=\"" << hex(style.colour) << "\"";
  if (style.vertical) {
    body_ << " transform=\"rotate(-90 " << number(at.x) << ' ' << number(at.y) << ")\"";
  }
  body_ << ">" << xmlEscaped(text) << "</text>\n";
}

double SvgCanvas::textWidth(const std::string& text, double size, bool bold) {
  return measure_.width(text, size, bold);
}

void SvgCanvas::pushClip(const FigureRect& rect) {
  const std::string id = "clip" + std::to_string(++clips_);
  body_ << "<clipPath id=\"" << id << "\"><rect " << rectAttributes(rect) << "/></clipPath>\n"
        << "<g clip-path=\"url(#" << id << ")\">\n";
}

void SvgCanvas::popClip() {
  body_ << "</g>\n";
}

void SvgCanvas::beginGroup(const std::string& name) {
  body_ << "<g class=\"" << xmlEscaped(name) << "\">\n";
}

void SvgCanvas::endGroup() {
  body_ << "</g>\n";
}

Result<std::string> SvgCanvas::finish() {
  if (!error_.isOk()) return error_;
  body_ << "</svg>\n";
  return body_.str();
}

}  // namespace segue::render::detail
