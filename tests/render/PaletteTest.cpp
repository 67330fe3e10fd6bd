#include "segue/render/Palette.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace segue::render {
namespace {

// How far apart two colours look: CIE76 distance in CIELAB (D65), after simulating a colour
// vision deficiency with Machado, Oliveira and Fernandes (2009) at full severity. A distance
// of about 2.3 is the smallest difference anyone notices; 15 reads as a different colour.
enum class Vision { Normal, Protanopia, Deuteranopia, Tritanopia };
constexpr std::array<Vision, 4> kVisions = {Vision::Normal, Vision::Protanopia,
                                            Vision::Deuteranopia, Vision::Tritanopia};
const char* nameOf(Vision vision) {
  switch (vision) {
    case Vision::Normal:
      return "normal vision";
    case Vision::Protanopia:
      return "protanopia";
    case Vision::Deuteranopia:
      return "deuteranopia";
    case Vision::Tritanopia:
      return "tritanopia";
  }
  return "";
}

using Vector3 = std::array<double, 3>;

double linear(std::uint8_t c) {
  const double v = c / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

Vector3 seenAs(Rgb colour, Vision vision) {
  static constexpr double kMachado[3][3][3] = {{{0.152286, 1.052583, -0.204868},
                                                {0.114503, 0.786281, 0.099216},
                                                {-0.003882, -0.048116, 1.051998}},
                                               {{0.367322, 0.860646, -0.227968},
                                                {0.280085, 0.672501, 0.047413},
                                                {-0.011820, 0.042940, 0.968881}},
                                               {{1.255528, -0.076749, -0.178779},
                                                {-0.078411, 0.930809, 0.147602},
                                                {0.004733, 0.691367, 0.303900}}};
  const Vector3 rgb = {linear(colour.r), linear(colour.g), linear(colour.b)};
  if (vision == Vision::Normal) return rgb;
  const auto& m = kMachado[static_cast<int>(vision) - 1];
  Vector3 out{};
  for (int i = 0; i < 3; ++i)
    out[i] = std::clamp(m[i][0] * rgb[0] + m[i][1] * rgb[1] + m[i][2] * rgb[2], 0.0, 1.0);
  return out;
}

Vector3 lab(const Vector3& rgb) {
  const double x = (0.4124 * rgb[0] + 0.3576 * rgb[1] + 0.1805 * rgb[2]) / 0.95047;
  const double y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
  const double z = (0.0193 * rgb[0] + 0.1192 * rgb[1] + 0.9505 * rgb[2]) / 1.08883;
  const auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
  return {116.0 * f(y) - 16.0, 500.0 * (f(x) - f(y)), 200.0 * (f(y) - f(z))};
}

double difference(Rgb a, Rgb b, Vision vision = Vision::Normal) {
  const Vector3 p = lab(seenAs(a, vision));
  const Vector3 q = lab(seenAs(b, vision));
  return std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
}

struct Named {
  std::string name;
  Rgb colour;
};

std::vector<Named> tracks() {
  std::vector<Named> out;
  for (const TrackRole role : kTrackRoles)
    out.push_back({toString(role), trackColour(role)});
  return out;
}
std::vector<Named> frameStates() {
  std::vector<Named> out;
  for (const FrameStatus status :
       {FrameStatus::Valid, FrameStatus::Exemplar, FrameStatus::Reestimated, FrameStatus::Rejected,
        FrameStatus::Refined})
    out.push_back({toString(status), frameStateColour(status)});
  return out;
}
std::vector<Named> jointStates() {
  std::vector<Named> out;
  for (const TrackingState state :
       {TrackingState::Tracked, TrackingState::Inferred, TrackingState::NotTracked})
    out.push_back({toString(state), jointStateColour(state)});
  return out;
}

constexpr double kDistinct = 15.0;

void expectDistinctForEveryone(const std::vector<Named>& palette) {
  for (std::size_t i = 0; i < palette.size(); ++i) {
    for (std::size_t j = i + 1; j < palette.size(); ++j) {
      for (const Vision vision : kVisions) {
        EXPECT_GE(difference(palette[i].colour, palette[j].colour, vision), kDistinct)
            << palette[i].name << " and " << palette[j].name << " under " << nameOf(vision);
      }
    }
  }
}

TEST(Palette, TracksAreDistinctUnderEveryColourVision) {
  expectDistinctForEveryone(tracks());
}

TEST(Palette, FrameStatesAreDistinctUnderEveryColourVision) {
  expectDistinctForEveryone(frameStates());
}

TEST(Palette, JointStatesAreDistinctUnderEveryColourVision) {
  expectDistinctForEveryone(jointStates());
}

// The fault this palette fixes: the sensor track and the re-estimated mark were both orange,
// the re-estimated track and "valid" both green, the truth and "exemplar" both blue.
TEST(Palette, NoFrameStateLooksLikeATrack) {
  for (const Named& track : tracks()) {
    for (const Named& state : frameStates())
      EXPECT_GE(difference(track.colour, state.colour), 30.0) << track.name << " / " << state.name;
    for (const Named& state : jointStates())
      EXPECT_GE(difference(track.colour, state.colour), 30.0) << track.name << " / " << state.name;
  }
}

// Skeletons are drawn on the 3D views' dark background and states on the timeline's dark
// strips; each must stand off them.
TEST(Palette, EveryColourStandsOffTheDarkBackgrounds) {
  const Rgb backgrounds[] = {{20, 20, 26}, {51, 54, 64}, {60, 62, 70}};
  for (const Rgb background : backgrounds) {
    for (const auto& palette : {tracks(), frameStates()}) {
      for (const Named& entry : palette)
        EXPECT_GE(difference(entry.colour, background), 30.0) << entry.name;
    }
  }
}

TEST(Palette, JointsNotTrackedShareTheRejectedRed) {
  EXPECT_EQ(jointStateColour(TrackingState::NotTracked), frameStateColour(FrameStatus::Rejected));
}

}  // namespace
}  // namespace segue::render
