#pragma once
// The frames of a segmented capture as the point sets fit accuracy and re-estimation read:
// views into the sequence (which must outlive them), a frame whose segmentation was judged
// implausible marked as such.

#include <vector>

#include "segue/analysis/FitAccuracy.h"
#include "segue/cloud/PersonCloudSequence.h"

namespace segue {

inline std::vector<PointSetView> pointSetViews(const PersonCloudSequence& sequence) {
  std::vector<PointSetView> views;
  views.reserve(static_cast<std::size_t>(sequence.frameCount()));
  for (std::int64_t f = 0; f < sequence.frameCount(); ++f) {
    views.push_back(
        {.x = sequence.xs(f).data(),
         .y = sequence.ys(f).data(),
         .z = sequence.zs(f).data(),
         .size = sequence.pointCount(f),
         .implausibleSegmentation = sequence.outcome(f) == FrameSegmentation::Implausible});
  }
  return views;
}

}  // namespace segue
