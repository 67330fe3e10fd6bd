#include "segue/analysis/TemporalSmoothing.h"

#include <cmath>
#include <vector>

namespace segue {

Result<SkeletonTrack> smoothTrackOverTime(const SkeletonTrack& track, double sigmaFrames) {
  if (!(sigmaFrames >= 0.0 && sigmaFrames <= 100.0)) {
    return Status(StatusCode::InvalidArgument, "temporal smoothing sigma must be 0 to 100 frames");
  }
  SkeletonTrack out = track;
  if (sigmaFrames == 0.0) return out;
  const auto radius = static_cast<std::int64_t>(std::ceil(3.0 * sigmaFrames));
  std::vector<float> weights(static_cast<std::size_t>(radius) + 1);
  for (std::int64_t d = 0; d <= radius; ++d) {
    const double x = static_cast<double>(d) / sigmaFrames;
    weights[static_cast<std::size_t>(d)] = static_cast<float>(std::exp(-0.5 * x * x));
  }
  const std::int64_t frames = track.frameCount();
  const int joints = track.jointCount();
  for (std::int64_t f = 0; f < frames; ++f) {
    for (int j = 0; j < joints; ++j) {
      const auto has = [&](std::int64_t g) {
        return track.states(g)[static_cast<std::size_t>(j)] != TrackingState::NotTracked &&
               track.position(g, j).allFinite();
      };
      if (!has(f)) continue;
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      float total = 0.0F;
      for (std::int64_t g = std::max<std::int64_t>(f - radius, 0);
           g <= std::min(f + radius, frames - 1); ++g) {
        if (!has(g)) continue;
        const float w = weights[static_cast<std::size_t>(std::abs(g - f))];
        sum += w * track.position(g, j);
        total += w;
      }
      out.position(f, j) = sum / total;
    }
  }
  return out;
}

}  // namespace segue
