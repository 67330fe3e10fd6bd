#pragma once
// The frames of a segmented capture as the point sets fit accuracy and re-estimation read:
// views into the sequence (which must outlive them), a frame whose segmentation was judged
// implausible marked as such.

#include <vector>

#include "segue/analysis/FitAccuracy.h"
#include "segue/cloud/PersonCloudSequence.h"

namespace segue {

inline PointSetView pointSetView(const PersonCloudSequence& sequence, std::int64_t frame) {
  return {.x = sequence.xs(frame).data(),
          .y = sequence.ys(frame).data(),
          .z = sequence.zs(frame).data(),
          .size = sequence.pointCount(frame),
          .implausibleSegmentation = sequence.outcome(frame) == FrameSegmentation::Implausible};
}

inline std::vector<PointSetView> pointSetViews(const PersonCloudSequence& sequence) {
  std::vector<PointSetView> views;
  views.reserve(static_cast<std::size_t>(sequence.frameCount()));
  for (std::int64_t f = 0; f < sequence.frameCount(); ++f)
    views.push_back(pointSetView(sequence, f));
  return views;
}

}  // namespace segue
