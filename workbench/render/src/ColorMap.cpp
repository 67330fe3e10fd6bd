#include "segue/render/ColorMap.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "ViridisTable.h"

namespace segue::render {

const char* toString(ColorMapKind kind) {
  switch (kind) {
    case ColorMapKind::Viridis:
      return "viridis";
    case ColorMapKind::Greys:
      return "greys";
  }
  return "?";
}

ColorMap ColorMap::of(ColorMapKind kind) {
  switch (kind) {
    case ColorMapKind::Viridis:
      return ColorMap({kViridisTable.begin(), kViridisTable.end()});
    case ColorMapKind::Greys:
      return ColorMap({{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}});
  }
  return ColorMap({{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}});
}

Rgb ColorMap::at(double t) const {
  assert(stops_.size() >= 2);
  if (!(t > 0.0)) t = 0.0;  // also catches NaN
  if (t > 1.0) t = 1.0;
  const double scaled = t * static_cast<double>(stops_.size() - 1);
  const auto lower = std::min(static_cast<std::size_t>(scaled), stops_.size() - 2);
  const double w = scaled - static_cast<double>(lower);
  const auto& a = stops_[lower];
  const auto& b = stops_[lower + 1];
  auto channel = [w](double x, double y) {
    return static_cast<std::uint8_t>(std::lround(255.0 * ((1.0 - w) * x + w * y)));
  };
  return {channel(a[0], b[0]), channel(a[1], b[1]), channel(a[2], b[2])};
}

double ValueRange::normalise(double value) const {
  const double span = high - low;
  if (!(span > 0.0)) return 0.0;
  return (value - low) / span;
}

ValueRange finiteRange(std::span<const float> values) {
  ValueRange range;
  for (const float v : values) {
    if (!std::isfinite(v)) continue;
    if (!range.hasValues) {
      range.low = range.high = v;
      range.hasValues = true;
    } else {
      range.low = std::min<double>(range.low, v);
      range.high = std::max<double>(range.high, v);
    }
  }
  return range;
}

void colourise(std::span<const float> values, const ValueRange& range, const ColorMap& map,
               Rgb missing, std::span<Rgb> out) {
  assert(values.size() == out.size());
  // A 256-entry table: matrices have millions of cells and the map is piecewise linear anyway.
  std::array<Rgb, 256> table{};
  for (std::size_t k = 0; k < table.size(); ++k)
    table[k] = map.at(static_cast<double>(k) / 255.0);
  for (std::size_t k = 0; k < values.size(); ++k) {
    const float v = values[k];
    if (!std::isfinite(v)) {
      out[k] = missing;
      continue;
    }
    const double t = std::clamp(range.normalise(v), 0.0, 1.0);
    out[k] = table[static_cast<std::size_t>(std::lround(t * 255.0))];
  }
}

Rgb categoricalColour(int index) {
  // Tableau 10: distinct on screen and in print.
  static constexpr std::array<Rgb, 10> kPalette = {{{78, 121, 167},
                                                    {242, 142, 43},
                                                    {225, 87, 89},
                                                    {118, 183, 178},
                                                    {89, 161, 79},
                                                    {237, 201, 72},
                                                    {176, 122, 161},
                                                    {255, 157, 167},
                                                    {156, 117, 95},
                                                    {186, 176, 172}}};
  const auto n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(((index % n) + n) % n)];
}

}  // namespace segue::render
