#pragma once
// Colours of the motion-graph panel, shared by the graph view (edges, nodes) and the player
// view (the current pose and the ghosted candidates), so a candidate reads the same in both.

#include <QColor>

#include <array>

#include "segue/render/Palette.h"

namespace segue::app::graphColours {

inline QColor selfLoop() {
  return {27, 140, 110};
}
inline QColor transition() {
  return {214, 39, 40};  // the heatmap's transition marks are red too
}
inline QColor selected() {
  return {0, 188, 212};  // the heatmap's highlight cyan
}
inline QColor current() {  // the pose being played: the sensor track's colour
  const render::Rgb c = render::trackColour(TrackRole::Sensor);
  return {c.r, c.g, c.b};
}
// The k-th candidate of a branch point (0-based), distinct from the colours above.
inline QColor candidate(int k) {
  static const std::array<QColor, 6> colours = {QColor(116, 72, 200), QColor(30, 110, 220),
                                                QColor(200, 60, 150), QColor(120, 150, 20),
                                                QColor(150, 90, 40),  QColor(90, 90, 90)};
  return colours[static_cast<std::size_t>(k) % colours.size()];
}
// Node fill by clip.
inline QColor clip(int c) {
  static const std::array<QColor, 6> colours = {QColor(70, 110, 170), QColor(90, 140, 90),
                                                QColor(160, 110, 60), QColor(120, 90, 150),
                                                QColor(60, 140, 150), QColor(150, 80, 90)};
  return colours[static_cast<std::size_t>(c) % colours.size()];
}

}  // namespace segue::app::graphColours
