// Seam jumps, bone-length change and smoothness of a stitched walk.

#include "segue/analysis/WalkMetrics.h"

#include "segue/analysis/Smoothness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace segue {
namespace {

double maxBoneLengthChange(const SkeletonTrack& raw, const SkeletonTrack& smoothed,
                           std::int64_t firstFrame, std::int64_t lastFrame) {
  double largest = 0.0;
  const auto bones = raw.jointSet().bones();
  for (std::int64_t f = firstFrame; f <= lastFrame; ++f) {
    for (const auto& [child, parent] : bones) {
      const double before =
          (raw.position(f, child) - raw.position(f, parent)).cast<double>().norm();
      const double after =
          (smoothed.position(f, child) - smoothed.position(f, parent)).cast<double>().norm();
      if (std::isfinite(before) && std::isfinite(after)) {
        largest = std::max(largest, std::abs(after - before));
      }
    }
  }
  return largest;
}

}  // namespace

Result<WalkMetrics> measureStitchedWalk(const StitchedWalk& walk, const GraphWalk& graphWalk,
                                        const FeatureSpec& spec, int window) {
  if (window < 1) {
    return Status(StatusCode::InvalidArgument,
                  "window N must be at least 1, got " + std::to_string(window));
  }
  const std::int64_t frames = walk.raw.frameCount();
  if (frames < 2 * static_cast<std::int64_t>(window) + 1 || walk.smoothed.frameCount() != frames) {
    return Status(StatusCode::InvalidArgument,
                  "the stitched walk has " + std::to_string(frames) +
                      " frames; its smoothness with window N = " + std::to_string(window) +
                      " needs at least 2N + 1 = " + std::to_string(2 * window + 1));
  }
  auto raw = PoseFeatures::extract(walk.raw, spec);
  if (!raw) return raw.status();
  auto smoothed = PoseFeatures::extract(walk.smoothed, spec);
  if (!smoothed) return smoothed.status();

  WalkMetrics metrics;
  metrics.window = window;
  std::set<std::int64_t> seamFrames;
  for (const StitchedSeam& seam : walk.seams) {
    if (seam.frame < 0 || seam.frame + 1 >= frames || seam.connection < 0 ||
        seam.connection >= static_cast<int>(graphWalk.connections.size())) {
      return Status(StatusCode::InvalidArgument, "seam after stitched frame " +
                                                     std::to_string(seam.frame) +
                                                     " does not belong to this walk");
    }
    seamFrames.insert(seam.frame);
    const WalkConnection& connection =
        graphWalk.connections[static_cast<std::size_t>(seam.connection)];
    SeamMetrics seamMetrics;
    seamMetrics.frame = seam.frame;
    seamMetrics.kind = connection.kind;
    seamMetrics.edgeCost = connection.cost;
    seamMetrics.replacedEachSide = seam.replacedEachSide;
    seamMetrics.jointsSmoothed = seam.jointsSmoothed;
    seamMetrics.jumpRaw = distPose(*raw, seam.frame, *raw, seam.frame + 1);
    seamMetrics.jumpSmoothed = distPose(*smoothed, seam.frame, *smoothed, seam.frame + 1);
    if (seam.replacedEachSide > 0) {
      seamMetrics.maxBoneLengthChange =
          maxBoneLengthChange(walk.raw, walk.smoothed, seam.frame - seam.replacedEachSide + 1,
                              seam.frame + seam.replacedEachSide);
    }
    metrics.seams.push_back(seamMetrics);
  }

  double stepSum = 0.0;
  std::int64_t steps = 0;
  for (std::int64_t t = 0; t + 1 < frames; ++t) {
    if (seamFrames.count(t) != 0) continue;
    const float step = distPose(*raw, t, *raw, t + 1);
    if (std::isnan(step)) continue;
    stepSum += step;
    ++steps;
  }
  metrics.typicalStep =
      steps == 0 ? std::numeric_limits<double>::quiet_NaN() : stepSum / static_cast<double>(steps);
  // The paper's smoothness, as the smoothness module defines it for any track.
  const SmoothnessOptions smoothnessOptions{.features = spec, .window = window};
  auto before = smoothness(walk.raw, smoothnessOptions);
  if (!before) return before.status();
  auto after = smoothness(walk.smoothed, smoothnessOptions);
  if (!after) return after.status();
  metrics.smoothnessRaw = before->meanDistMotion;
  metrics.smoothnessSmoothed = after->meanDistMotion;
  return metrics;
}

}  // namespace segue
