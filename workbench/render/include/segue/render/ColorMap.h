#pragma once
// Colour maps for matrices and clouds, with no rendering dependency: the CLI, the GUI's image
// views and the VTK exporters all colour values the same way.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace segue::render {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  bool operator==(const Rgb&) const = default;
};

enum class ColorMapKind : std::uint8_t {
  Viridis,  // perceptually uniform, readable in greyscale print: the default for matrices
  Greys,    // black (low) to white (high)
};
const char* toString(ColorMapKind kind);

// A piecewise-linear map from [0, 1] to colours through evenly spaced stops.
class ColorMap {
 public:
  static ColorMap of(ColorMapKind kind);

  // t is clamped to [0, 1]; NaN maps to low().
  Rgb at(double t) const;
  Rgb low() const { return at(0.0); }
  Rgb high() const { return at(1.0); }
  // Stops as linear RGB in [0, 1], evenly spaced over [0, 1] (for VTK transfer functions).
  const std::vector<std::array<double, 3>>& stops() const { return stops_; }

 private:
  explicit ColorMap(std::vector<std::array<double, 3>> stops) : stops_(std::move(stops)) {}
  std::vector<std::array<double, 3>> stops_;
};

// The closed range of the finite values; valid() is false when there are none.
struct ValueRange {
  double low = 0.0;
  double high = 0.0;
  bool hasValues = false;
  bool valid() const { return hasValues; }
  // Maps a value to [0, 1]; a range of one value maps everything to 0.
  double normalise(double value) const;
};
ValueRange finiteRange(std::span<const float> values);

// Colours values (any layout) into `out` (same size): NaN and infinities take `missing`.
void colourise(std::span<const float> values, const ValueRange& range, const ColorMap& map,
               Rgb missing, std::span<Rgb> out);

// Distinct colours for categories (segment labels, tracks), cycling after the last.
Rgb categoricalColour(int index);

}  // namespace segue::render
