#include "HeatmapSvg.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "AtomicFile.h"
#include "segue/util/XmlText.h"

namespace segue::render {

HeatmapMarkStyle heatmapMarkStyle(HeatmapMarkKind kind) {
  switch (kind) {
    case HeatmapMarkKind::SelfLoop:
      return {.colour = {255, 255, 255}, .size = 12.0F};
    case HeatmapMarkKind::Transition:
      return {.colour = {255, 40, 40}, .size = 16.0F};
    case HeatmapMarkKind::Highlight:
      return {.colour = {0, 220, 255}, .size = 14.0F};
  }
  return {};
}

std::vector<double> niceTicks(double low, double high, int count) {
  std::vector<double> ticks;
  if (!(high > low) || count < 1) {
    ticks.push_back(low);
    return ticks;
  }
  const double rough = (high - low) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(rough)));
  double step = magnitude;
  for (const double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * magnitude;
    if (step >= rough) break;
  }
  const double first = std::ceil(low / step - 1e-9) * step;
  for (double t = first; t <= high + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

std::string pngBase64(const std::vector<Rgb>& pixels, int width, int height) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  // VTK images start at the bottom row; PNG writers flip them back.
  auto* data = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int y = 0; y < height; ++y) {
    const Rgb* row = pixels.data() + static_cast<std::size_t>(height - 1 - y) * width;
    for (int x = 0; x < width; ++x) {
      unsigned char* out = data + (static_cast<std::size_t>(y) * width + x) * 3;
      out[0] = row[x].r;
      out[1] = row[x].g;
      out[2] = row[x].b;
    }
  }
  vtkNew<vtkPNGWriter> writer;
  writer->WriteToMemoryOn();
  writer->SetInputData(image);
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string encoded;
  const vtkIdType size = bytes->GetNumberOfTuples();
  encoded.reserve(static_cast<std::size_t>(size / 3 + 1) * 4);
  for (vtkIdType k = 0; k < size; k += 3) {
    const unsigned b0 = bytes->GetValue(k);
    const unsigned b1 = k + 1 < size ? bytes->GetValue(k + 1) : 0U;
    const unsigned b2 = k + 2 < size ? bytes->GetValue(k + 2) : 0U;
    const unsigned triple = (b0 << 16U) | (b1 << 8U) | b2;
    encoded.push_back(kAlphabet[(triple >> 18U) & 63U]);
    encoded.push_back(kAlphabet[(triple >> 12U) & 63U]);
    encoded.push_back(k + 1 < size ? kAlphabet[(triple >> 6U) & 63U] : '=');
    encoded.push_back(k + 2 < size ? kAlphabet[triple & 63U] : '=');
  }
  return encoded;
}

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string hex(Rgb c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c.r, c.g, c.b);
  return text;
}

}  // namespace

Status writeHeatmapSvg(std::span<const float> shown, HeatmapLayout& layout,
                       const HeatmapStyle& style, const ColorMap& map,
                       const std::filesystem::path& path) {
  const double width = style.width;
  const double height = style.height;
  layout.left = 80.0;
  layout.right = width - 130.0;
  layout.top = style.title.empty() ? 20.0 : 48.0;
  layout.bottom = height - 60.0;
  const double plotW = layout.right - layout.left;
  const double plotH = layout.bottom - layout.top;

  const auto cellCols = static_cast<int>(layout.displayCols);
  const auto cellRows = static_cast<int>(layout.displayRows);
  std::vector<Rgb> colours(shown.size());
  colourise(shown, layout.range, map, style.missingColour, colours);
  // Row 0 is drawn at the bottom, so the image's top row is the last matrix row.
  std::vector<Rgb> flipped(colours.size());
  for (int r = 0; r < cellRows; ++r) {
    std::copy_n(colours.begin() + static_cast<std::ptrdiff_t>(r) * cellCols, cellCols,
                flipped.begin() + static_cast<std::ptrdiff_t>(cellRows - 1 - r) * cellCols);
  }
  std::vector<Rgb> bar(256);
  for (int k = 0; k < 256; ++k)
    bar[static_cast<std::size_t>(k)] = map.at((255 - k) / 255.0);

  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
      << "width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << ' '
      << height << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!style.title.empty()) {
    svg << "<text x=\"" << width / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">"
        << xmlEscaped(style.title) << "</text>\n";
  }
  svg << "<image x=\"" << layout.left << "\" y=\"" << layout.top << "\" width=\"" << plotW
      << "\" height=\"" << plotH << "\" preserveAspectRatio=\"none\" "
      << "style=\"image-rendering:pixelated\" xlink:href=\"data:image/png;base64,"
      << pngBase64(flipped, cellCols, cellRows) << "\"/>\n";
  svg << "<rect x=\"" << layout.left << "\" y=\"" << layout.top << "\" width=\"" << plotW
      << "\" height=\"" << plotH << "\" fill=\"none\" stroke=\"black\"/>\n";

  // Axis ticks and labels in matrix indices.
  for (const double t : niceTicks(0.0, static_cast<double>(layout.cols), 8)) {
    const double x = layout.left + t / static_cast<double>(layout.cols) * plotW;
    svg << "<line x1=\"" << x << "\" y1=\"" << layout.bottom << "\" x2=\"" << x << "\" y2=\""
        << layout.bottom + 5 << "\" stroke=\"black\"/><text x=\"" << x << "\" y=\""
        << layout.bottom + 18 << "\" text-anchor=\"middle\">" << number(t) << "</text>\n";
  }
  for (const double t : niceTicks(0.0, static_cast<double>(layout.rows), 8)) {
    const double y = layout.bottom - t / static_cast<double>(layout.rows) * plotH;
    svg << "<line x1=\"" << layout.left - 5 << "\" y1=\"" << y << "\" x2=\"" << layout.left
        << "\" y2=\"" << y << "\" stroke=\"black\"/><text x=\"" << layout.left - 8 << "\" y=\""
        << y + 4 << "\" text-anchor=\"end\">" << number(t) << "</text>\n";
  }
  svg << "<text x=\"" << layout.left + plotW / 2 << "\" y=\"" << height - 20
      << "\" text-anchor=\"middle\" font-size=\"14\">" << xmlEscaped(style.colAxisTitle)
      << "</text>\n";
  svg << "<text transform=\"translate(22," << layout.top + plotH / 2
      << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"14\">"
      << xmlEscaped(style.rowAxisTitle) << "</text>\n";

  // Colour bar with its value ticks.
  const double barX = width - 110.0;
  svg << "<image x=\"" << barX << "\" y=\"" << layout.top << "\" width=\"20\" height=\"" << plotH
      << "\" preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,"
      << pngBase64(bar, 1, 256) << "\"/>\n";
  svg << "<rect x=\"" << barX << "\" y=\"" << layout.top << "\" width=\"20\" height=\"" << plotH
      << "\" fill=\"none\" stroke=\"black\"/>\n";
  const ValueRange& range = layout.range;
  for (const double t : niceTicks(range.low, range.high, 6)) {
    const double y = layout.bottom - std::clamp(range.normalise(t), 0.0, 1.0) * plotH;
    svg << "<line x1=\"" << barX + 20 << "\" y1=\"" << y << "\" x2=\"" << barX + 25 << "\" y2=\""
        << y << "\" stroke=\"black\"/><text x=\"" << barX + 28 << "\" y=\"" << y + 4 << "\">"
        << number(t) << "</text>\n";
  }
  svg << "<text x=\"" << barX + 10 << "\" y=\"" << layout.top - 6 << "\" text-anchor=\"middle\">"
      << xmlEscaped(style.legendTitle) << "</text>\n";

  for (const HeatmapMark& mark : style.marks) {
    const double x = layout.pixelX(mark.col);
    const double y = layout.pixelY(mark.row);
    const HeatmapMarkStyle markStyle = heatmapMarkStyle(mark.kind);
    const double r = markStyle.size / 2.0;
    const std::string colour = hex(markStyle.colour);
    // Filled marks with a dark outline, as in the PNG and PDF figures.
    svg << "<g class=\"" << toString(mark.kind) << "\" fill=\"" << colour
        << "\" stroke=\"black\" stroke-width=\"1.5\">";
    switch (mark.kind) {
      case HeatmapMarkKind::SelfLoop:
        svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\"/>";
        break;
      case HeatmapMarkKind::Transition:
        svg << "<polygon points=\"" << x << ',' << y - r << ' ' << x + r << ',' << y << ' ' << x
            << ',' << y + r << ' ' << x - r << ',' << y << "\"/>";
        break;
      case HeatmapMarkKind::Highlight:
        svg << "<rect x=\"" << x - r << "\" y=\"" << y - r << "\" width=\"" << 2 * r
            << "\" height=\"" << 2 * r << "\"/>";
        break;
    }
    svg << "</g>\n";
  }
  svg << "</svg>\n";

  const std::filesystem::path partial = detail::partialPathFor(path);
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << svg.str();
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      return Status(StatusCode::IoError, "cannot write the SVG file", {.file = path.string()});
    }
  }
  return detail::commitPartial(partial, path);
}

}  // namespace segue::render
