#include "segue/render/Palette.h"

namespace segue::render {

Rgb trackColour(TrackRole role) {
  switch (role) {
    case TrackRole::Sensor:
      return {230, 159, 0};
    case TrackRole::Reestimated:
      return {0, 158, 115};
    case TrackRole::GroundTruth:
      return {86, 180, 233};
    case TrackRole::Derived:
      return {204, 121, 167};
    case TrackRole::Fitted:
      return {240, 228, 66};
  }
  return {255, 255, 255};
}

Rgb frameStateColour(FrameStatus status) {
  switch (status) {
    case FrameStatus::Valid:
      return {150, 150, 150};
    case FrameStatus::Exemplar:
      return {230, 230, 230};
    case FrameStatus::Reestimated:
      return {0, 90, 160};
    case FrameStatus::Refined:
      return {170, 110, 240};
    case FrameStatus::Rejected:
      return {200, 40, 40};
  }
  return {200, 40, 40};
}

Rgb jointStateColour(TrackingState state) {
  switch (state) {
    case TrackingState::Tracked:
      return {170, 170, 170};
    case TrackingState::Inferred:
      return {70, 70, 70};
    case TrackingState::NotTracked:
      return frameStateColour(FrameStatus::Rejected);
  }
  return frameStateColour(FrameStatus::Rejected);
}

}  // namespace segue::render
