#include "segue/analysis/Smoothness.h"

#include <string>
#include <vector>

namespace segue {

Status SmoothnessOptions::validate() const {
  if (window < 1) {
    return Status(StatusCode::InvalidArgument,
                  "DistMotion window must be at least 1, found " + std::to_string(window));
  }
  return Status::ok();
}

Result<SmoothnessResult> smoothness(const SkeletonTrack& track, const SmoothnessOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  SEGUE_RETURN_IF_ERROR(options.features.validate(track.jointSet()));
  const int n = options.window;
  const std::int64_t frames = track.frameCount();
  const Location where{.field = "track " + track.name()};
  if (frames < 2 * static_cast<std::int64_t>(n) + 1) {
    return Status(StatusCode::InvalidArgument,
                  "clip of " + std::to_string(frames) +
                      " frames is too short for smoothness "
                      "with window " +
                      std::to_string(n) + " (needs at least " + std::to_string(2 * n + 1) + ")",
                  where);
  }
  // The features decide which frames are whole (every feature joint and the hip centre, by the
  // same Pelvis-or-both-hips rule DistPose uses); prefix sums answer "is this window whole".
  auto features = PoseFeatures::extract(track, options.features);
  if (!features) return features.status();
  std::vector<std::int64_t> incomplete(static_cast<std::size_t>(frames) + 1, 0);
  for (std::int64_t f = 0; f < frames; ++f) {
    incomplete[static_cast<std::size_t>(f) + 1] =
        incomplete[static_cast<std::size_t>(f)] + (features->frameValid(f) ? 0 : 1);
  }
  // Which pairs count: a track whose feature joints are never all tracked is refused with that
  // reason.
  std::vector<std::int64_t> pairs;
  SmoothnessResult result;
  for (std::int64_t t = n - 1; t + 1 < frames - n; ++t) {
    // Frames read by DistMotion(t, t + 1): t + 1 - N .. t + 1 + N.
    const auto first = static_cast<std::size_t>(t + 1 - n);
    const auto last = static_cast<std::size_t>(t + 1 + n);
    if (incomplete[last + 1] - incomplete[first] != 0) {
      ++result.skippedTerms;
    } else {
      pairs.push_back(t);
    }
  }
  if (pairs.empty()) {
    return Status(StatusCode::InvalidArgument,
                  "no frame pair has every feature joint tracked in both windows (" +
                      std::to_string(result.skippedTerms) + " pairs skipped)",
                  where);
  }

  double sum = 0.0;
  for (const std::int64_t t : pairs) {
    sum += static_cast<double>(distMotion(*features, t, *features, t + 1, n));
  }
  result.terms = static_cast<std::int64_t>(pairs.size());
  result.meanDistMotion = sum / static_cast<double>(result.terms);
  return result;
}

}  // namespace segue
