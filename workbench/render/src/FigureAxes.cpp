#include "FigureAxes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace segue::render::detail {

namespace {

// Cap height of the figure font, in em: text centred on a line sits this high above it.
constexpr double kCapHeight = 0.73;
constexpr double kLabelGap = 3.0;  // between a tick's end and its label
constexpr double kTitleGap = 5.0;  // between tick labels and the axis title
constexpr double kDescent = 0.24;  // below the baseline, in em

double labelBaselineBelow(double axisY) {
  return axisY + kTickLength + kLabelGap + kCapHeight * kLabelSize;
}

double axisTitleBaselineBelow(double axisY) {
  return labelBaselineBelow(axisY) + kDescent * kLabelSize + kTitleGap +
         kCapHeight * kAxisTitleSize;
}

}  // namespace

double niceStep(double low, double high, int count) {
  if (!(high > low) || count < 1) return 1.0;
  const double rough = (high - low) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(rough)));
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (factor * magnitude >= rough * (1.0 - 1e-9)) return factor * magnitude;
  }
  return 10.0 * magnitude;
}

std::vector<double> niceTicks(double low, double high, int count) {
  if (!(high > low) || count < 1) return {low};
  const double step = niceStep(low, high, count);
  std::vector<double> ticks;
  const double first = std::ceil(low / step - 1e-9);
  for (double k = first; k * step <= high + step * 1e-9; k += 1.0) {
    const double t = k * step;  // multiplied, not summed: no drift over many ticks
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

NiceRange niceRange(double low, double high, int count) {
  if (!std::isfinite(low) || !std::isfinite(high) || high < low) return {};
  if (high == low) {
    // One value: a unit (or 10 %) band around it, so it draws mid-height.
    const double half = low == 0.0 ? 0.5 : std::abs(low) * 0.1;
    low -= half;
    high += half;
  }
  const double step = niceStep(low, high, count);
  return {.low = std::floor(low / step + 1e-9) * step,
          .high = std::ceil(high / step - 1e-9) * step};
}

std::string tickLabel(double value, double step) {
  char text[40];
  if (std::abs(value) >= 1e6 || (step < 1e-4 && value != 0.0)) {
    std::snprintf(text, sizeof text, "%g", value);
    return text;
  }
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string out = text;
  if (out.find('.') != std::string::npos) {
    out.erase(out.find_last_not_of('0') + 1);
    if (out.back() == '.') out.pop_back();
  }
  return out == "-0" ? "0" : out;
}

std::vector<AxisTick> numericTicks(double low, double high, int count) {
  if (!(high > low)) {
    char text[40];
    std::snprintf(text, sizeof text, "%g", low);
    return {{.value = low, .label = text}};
  }
  const double step = niceStep(low, high, count);
  std::vector<AxisTick> ticks;
  for (const double value : niceTicks(low, high, count))
    ticks.push_back({.value = value, .label = tickLabel(value, step)});
  return ticks;
}

int tickCountFor(double length, double spacing) {
  return std::max(2, static_cast<int>(length / spacing));
}

double topBand(const std::string& title) {
  return title.empty() ? 14.0 : kPad + kTitleSize + 10.0;
}

double bottomBand(const std::string& axisTitle) {
  const double lowest = axisTitle.empty() ? labelBaselineBelow(0.0) + kDescent * kLabelSize
                                          : axisTitleBaselineBelow(0.0) + kDescent * kAxisTitleSize;
  return lowest + kPad - 4.0;
}

double leftBand(FigureCanvas& canvas, std::span<const AxisTick> ticks,
                const std::string& axisTitle) {
  double widest = 0.0;
  for (const AxisTick& tick : ticks)
    widest = std::max(widest, canvas.textWidth(tick.label, kLabelSize, false));
  const double title = axisTitle.empty() ? 0.0 : kAxisTitleSize + kTitleGap;
  return kPad + title + widest + kLabelGap + kTickLength;
}

void drawBackground(FigureCanvas& canvas, double width, double height) {
  canvas.fillRect({.left = 0.0, .top = 0.0, .right = width, .bottom = height}, {255, 255, 255});
}

void drawTitle(FigureCanvas& canvas, double width, const std::string& title) {
  canvas.text({width / 2.0, kPad + kCapHeight * kTitleSize}, title,
              {.size = kTitleSize, .anchor = TextAnchor::Middle});
}

void drawGrid(FigureCanvas& canvas, const FigureRect& area, const AxisMap& x,
              std::span<const AxisTick> xTicks, const AxisMap& y,
              std::span<const AxisTick> yTicks) {
  const Stroke grid{.colour = kGridColour, .width = 1.0};
  for (const AxisTick& tick : xTicks) {
    const double px = x(tick.value);
    canvas.segment({px, area.top}, {px, area.bottom}, grid);
  }
  for (const AxisTick& tick : yTicks) {
    const double py = y(tick.value);
    canvas.segment({area.left, py}, {area.right, py}, grid);
  }
}

void drawBottomAxis(FigureCanvas& canvas, const FigureRect& area, const AxisMap& x,
                    std::span<const AxisTick> ticks, const std::string& title) {
  const Stroke ink{.colour = kInk, .width = 1.0};
  canvas.segment({area.left, area.bottom}, {area.right, area.bottom}, ink);
  const double labelY = labelBaselineBelow(area.bottom);
  for (const AxisTick& tick : ticks) {
    const double px = x(tick.value);
    canvas.segment({px, area.bottom}, {px, area.bottom + kTickLength}, ink);
    canvas.text({px, labelY}, tick.label, {.size = kLabelSize, .anchor = TextAnchor::Middle});
  }
  canvas.text({(area.left + area.right) / 2.0, axisTitleBaselineBelow(area.bottom)}, title,
              {.size = kAxisTitleSize, .bold = true, .anchor = TextAnchor::Middle});
}

void drawLeftAxis(FigureCanvas& canvas, const FigureRect& area, const AxisMap& y,
                  std::span<const AxisTick> ticks, const std::string& title) {
  const Stroke ink{.colour = kInk, .width = 1.0};
  canvas.segment({area.left, area.top}, {area.left, area.bottom}, ink);
  for (const AxisTick& tick : ticks) {
    const double py = y(tick.value);
    canvas.segment({area.left - kTickLength, py}, {area.left, py}, ink);
    canvas.text({area.left - kTickLength - kLabelGap, baselineCentredOn(py, kLabelSize)},
                tick.label, {.size = kLabelSize, .anchor = TextAnchor::End});
  }
  // Turned text: its glyphs lie left of the baseline, so the baseline is one cap height in.
  canvas.text(
      {kPad + kCapHeight * kAxisTitleSize, (area.top + area.bottom) / 2.0}, title,
      {.size = kAxisTitleSize, .bold = true, .anchor = TextAnchor::Middle, .vertical = true});
}

void drawLegend(FigureCanvas& canvas, const FigureRect& area,
                std::span<const LegendEntry> entries) {
  constexpr double kInset = 8.0;
  constexpr double kRow = 18.0;
  constexpr double kSample = 24.0;
  constexpr double kMargin = 6.0;
  double widest = 0.0;
  int shown = 0;
  for (const LegendEntry& entry : entries) {
    if (entry.name.empty()) continue;
    widest = std::max(widest, canvas.textWidth(entry.name, kLabelSize, false));
    ++shown;
  }
  if (shown == 0) return;
  const double boxWidth = kMargin + kSample + kMargin + widest + kMargin;
  const FigureRect box{.left = area.right - kInset - boxWidth,
                       .top = area.top + kInset,
                       .right = area.right - kInset,
                       .bottom = area.top + kInset + kMargin + shown * kRow};
  canvas.beginGroup("legend");
  canvas.fillRect(box, {255, 255, 255});
  canvas.strokeRect(box, {.colour = kInk, .width = 1.0});
  double rowMiddle = box.top + kMargin / 2.0 + kRow / 2.0;
  for (const LegendEntry& entry : entries) {
    if (entry.name.empty()) continue;
    const double sampleLeft = box.left + kMargin;
    if (entry.filled) {
      const FigureRect swatch{.left = sampleLeft,
                              .top = rowMiddle - 5.0,
                              .right = sampleLeft + kSample,
                              .bottom = rowMiddle + 5.0};
      canvas.fillRect(swatch, entry.colour);
      canvas.strokeRect(swatch, {.colour = kInk, .width = 1.0});
    } else {
      canvas.segment({sampleLeft, rowMiddle}, {sampleLeft + kSample, rowMiddle},
                     {.colour = entry.colour, .width = entry.lineWidth});
    }
    canvas.text({sampleLeft + kSample + kMargin, baselineCentredOn(rowMiddle, kLabelSize)},
                entry.name, {.size = kLabelSize});
    rowMiddle += kRow;
  }
  canvas.endGroup();
}

}  // namespace segue::render::detail
