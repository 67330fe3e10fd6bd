#include "segue/render/ColorMap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace segue::render {
namespace {

TEST(ColorMap, EndsAreTheFirstAndLastStops) {
  const ColorMap viridis = ColorMap::of(ColorMapKind::Viridis);
  // viridis runs from dark purple to yellow
  EXPECT_EQ(viridis.low(), (Rgb{68, 1, 84}));
  EXPECT_EQ(viridis.high(), (Rgb{253, 231, 37}));
  EXPECT_EQ(viridis.at(-3.0), viridis.low());
  EXPECT_EQ(viridis.at(7.0), viridis.high());
  EXPECT_EQ(viridis.at(std::nan("")), viridis.low());
  const ColorMap greys = ColorMap::of(ColorMapKind::Greys);
  EXPECT_EQ(greys.at(0.5), (Rgb{128, 128, 128}));
}

// Entries of the published 256-entry viridis table, as 8-bit colours: the map is the table
// itself, not an approximation through a few stops (those were up to 13/255 off).
TEST(ColorMap, ViridisIsThePublishedTable) {
  const ColorMap viridis = ColorMap::of(ColorMapKind::Viridis);
  EXPECT_EQ(viridis.stops().size(), 256U);
  const std::pair<int, Rgb> published[] = {
      {0, {68, 1, 84}},     {32, {71, 45, 123}},   {64, {59, 82, 139}},  {128, {33, 145, 140}},
      {192, {94, 201, 98}}, {230, {189, 223, 38}}, {255, {253, 231, 37}}};
  for (const auto& [index, colour] : published)
    EXPECT_EQ(viridis.at(index / 255.0), colour) << "entry " << index;
}

TEST(ColorMap, ViridisGetsBrighterThroughout) {
  // Perceived lightness rises monotonically: what makes the map readable in greyscale print.
  const ColorMap viridis = ColorMap::of(ColorMapKind::Viridis);
  double previous = -1.0;
  for (int k = 0; k <= 50; ++k) {
    const Rgb c = viridis.at(k / 50.0);
    const double luma = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(luma, previous) << "at " << k / 50.0;
    previous = luma;
  }
}

TEST(ColorMap, FiniteRangeSkipsNaNAndInfinity) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> values = {std::nanf(""), 3.0F, -inf, -2.0F, 8.5F, inf};
  const ValueRange range = finiteRange(values);
  ASSERT_TRUE(range.valid());
  EXPECT_EQ(range.low, -2.0);
  EXPECT_EQ(range.high, 8.5);
  EXPECT_FALSE(finiteRange(std::vector<float>{std::nanf("")}).valid());
  EXPECT_DOUBLE_EQ(range.normalise(3.25), 0.5);
}

TEST(ColorMap, ColouriseUsesTheMissingColourForNaN) {
  const ColorMap greys = ColorMap::of(ColorMapKind::Greys);
  const std::vector<float> values = {0.0F, std::nanf(""), 10.0F, 5.0F, 20.0F};
  std::vector<Rgb> out(values.size());
  const Rgb missing{1, 2, 3};
  colourise(values, {.low = 0.0, .high = 10.0, .hasValues = true}, greys, missing, out);
  EXPECT_EQ(out[0], (Rgb{0, 0, 0}));
  EXPECT_EQ(out[1], missing);
  EXPECT_EQ(out[2], (Rgb{255, 255, 255}));
  EXPECT_EQ(out[3], (Rgb{128, 128, 128}));
  EXPECT_EQ(out[4], (Rgb{255, 255, 255}));  // clamped
}

TEST(ColorMap, CategoricalColoursAreDistinctAndCycle) {
  for (int a = 0; a < 10; ++a) {
    for (int b = a + 1; b < 10; ++b)
      EXPECT_NE(categoricalColour(a), categoricalColour(b));
  }
  EXPECT_EQ(categoricalColour(12), categoricalColour(2));
  EXPECT_EQ(categoricalColour(-1), categoricalColour(9));
}

}  // namespace
}  // namespace segue::render
