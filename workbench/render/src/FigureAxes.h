#pragma once
// What line plots, bar charts and heatmaps share on a FigureCanvas: nice tick values, the
// margins that titles and tick labels need, axes, grid, title and legend. Sizes follow the
// VTK charts the GUI shows, so written figures look like the live ones.

#include <span>
#include <string>
#include <vector>

#include "FigureCanvas.h"

namespace segue::render::detail {

inline constexpr double kTitleSize = 16.0;
inline constexpr double kLabelSize = 12.0;      // tick labels and legend entries
inline constexpr double kAxisTitleSize = 12.0;  // bold
inline constexpr double kPad = 10.0;            // between the figure's edge and any text
inline constexpr double kTickLength = 5.0;
inline constexpr Rgb kInk{0, 0, 0};
inline constexpr Rgb kGridColour{242, 242, 242};

// The 1, 2 or 5 x 10^k step that cuts [low, high] into at most about `count` intervals.
double niceStep(double low, double high, int count);
// The multiples of niceStep inside [low, high]; {low} when the range is empty.
std::vector<double> niceTicks(double low, double high, int count);
// [low, high] widened outwards to whole nice steps: an automatic axis range.
struct NiceRange {
  double low = 0.0;
  double high = 1.0;
};
NiceRange niceRange(double low, double high, int count);
// A tick value with as many decimals as its step needs: "0.05", "1.5", "20".
std::string tickLabel(double value, double step);

// A linear map from axis values to figure units.
struct AxisMap {
  double low = 0.0;  // axis values at `from` and `to`
  double high = 1.0;
  double from = 0.0;
  double to = 1.0;
  double operator()(double value) const {
    return from + (value - low) / (high - low) * (to - from);
  }
};

struct AxisTick {
  double value = 0.0;
  std::string label;
};
// Nice ticks of [low, high] with their labels.
std::vector<AxisTick> numericTicks(double low, double high, int count);
// How many ticks fit along `length` units with `spacing` units between them (at least 2).
int tickCountFor(double length, double spacing);

// Margins: above the plot area (title), below it (tick labels, axis title) and left of it
// (tick labels, rotated axis title).
double topBand(const std::string& title);
double bottomBand(const std::string& axisTitle);
double leftBand(FigureCanvas& canvas, std::span<const AxisTick> ticks,
                const std::string& axisTitle);

void drawBackground(FigureCanvas& canvas, double width, double height);
void drawTitle(FigureCanvas& canvas, double width, const std::string& title);
// Light lines across `area` at the ticks of both axes, under the data.
void drawGrid(FigureCanvas& canvas, const FigureRect& area, const AxisMap& x,
              std::span<const AxisTick> xTicks, const AxisMap& y, std::span<const AxisTick> yTicks);
// The axis line along the bottom (left) edge of `area`, ticks pointing out, labels, title.
void drawBottomAxis(FigureCanvas& canvas, const FigureRect& area, const AxisMap& x,
                    std::span<const AxisTick> ticks, const std::string& title);
void drawLeftAxis(FigureCanvas& canvas, const FigureRect& area, const AxisMap& y,
                  std::span<const AxisTick> ticks, const std::string& title);

struct LegendEntry {
  std::string name;
  Rgb colour;
  bool filled = false;  // a filled box (bars); otherwise a line sample of `lineWidth`
  double lineWidth = 2.0;
};
// A boxed list in the top-right corner of `area`; entries without a name are left out.
void drawLegend(FigureCanvas& canvas, const FigureRect& area, std::span<const LegendEntry> entries);

}  // namespace segue::render::detail
