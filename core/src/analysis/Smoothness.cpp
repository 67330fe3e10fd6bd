#include "segue/analysis/Smoothness.h"

#include <algorithm>
#include <optional>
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

namespace {

// The pairs (t, t + 1) of a track whose windows are whole, as a flag per t, with the features
// DistMotion reads.
struct DefinedPairs {
  PoseFeatures features;
  std::vector<std::uint8_t> defined;  // by t; 1: DistMotion(t, t + 1) is defined
  std::int64_t count = 0;
};

Result<DefinedPairs> definedPairs(const SkeletonTrack& track, const SmoothnessOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  SEGUE_RETURN_IF_ERROR(options.features.validate(track.jointSet()));
  const int n = options.window;
  const std::int64_t frames = track.frameCount();
  const Location where{.field = "track " + track.name()};
  if (frames < 2 * static_cast<std::int64_t>(n) + 1) {
    return Status(StatusCode::InvalidArgument,
                  "clip of " + std::to_string(frames) +
                      " frames is too short for smoothness with window " + std::to_string(n) +
                      " (needs at least " + std::to_string(2 * n + 1) + ")",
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
  DefinedPairs result{.features = std::move(features).value(),
                      .defined = std::vector<std::uint8_t>(static_cast<std::size_t>(frames), 0)};
  for (std::int64_t t = n - 1; t + 1 < frames - n; ++t) {
    // Frames read by DistMotion(t, t + 1): t + 1 - N .. t + 1 + N.
    const auto first = static_cast<std::size_t>(t + 1 - n);
    const auto last = static_cast<std::size_t>(t + 1 + n);
    if (incomplete[last + 1] - incomplete[first] == 0) {
      result.defined[static_cast<std::size_t>(t)] = 1;
      ++result.count;
    }
  }
  return result;
}

std::int64_t candidatePairs(std::int64_t frames, int window) {
  return std::max<std::int64_t>(frames - 2 * static_cast<std::int64_t>(window), 0);
}

// The mean of DistMotion(t, t + 1) over the flagged t.
SmoothnessResult meanOver(const DefinedPairs& pairs, std::span<const std::uint8_t> use,
                          int window) {
  SmoothnessResult result;
  double sum = 0.0;
  for (std::size_t t = 0; t < use.size(); ++t) {
    if (use[t] == 0) continue;
    const auto frame = static_cast<std::int64_t>(t);
    sum +=
        static_cast<double>(distMotion(pairs.features, frame, pairs.features, frame + 1, window));
    ++result.terms;
  }
  result.skippedTerms = candidatePairs(pairs.features.frameCount(), window) - result.terms;
  result.meanDistMotion = result.terms > 0 ? sum / static_cast<double>(result.terms) : 0.0;
  return result;
}

// A track whose feature joints are never all tracked over a window is refused with that reason.
Status noWholePair(const SkeletonTrack& track, int window) {
  return Status(StatusCode::InvalidArgument,
                "no frame pair has every feature joint tracked in both windows (" +
                    std::to_string(candidatePairs(track.frameCount(), window)) + " pairs skipped)",
                Location{.field = "track " + track.name()});
}

}  // namespace

Result<SmoothnessResult> smoothness(const SkeletonTrack& track, const SmoothnessOptions& options) {
  auto pairs = definedPairs(track, options);
  if (!pairs) return pairs.status();
  if (pairs->count == 0) return noWholePair(track, options.window);
  return meanOver(*pairs, pairs->defined, options.window);
}

std::vector<Result<SmoothnessResult>> smoothnessOnCommonPairs(
    std::span<const SkeletonTrack* const> tracks, const SmoothnessOptions& options) {
  std::vector<Result<SmoothnessResult>> results(tracks.size(),
                                                Status(StatusCode::NotFound, "no such track"));
  std::vector<std::optional<DefinedPairs>> pairs(tracks.size());
  std::vector<std::uint8_t> common;
  std::int64_t frames = -1;
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    if (tracks[k] == nullptr) continue;
    auto defined = definedPairs(*tracks[k], options);
    if (!defined || defined->count == 0) {
      results[k] = defined ? noWholePair(*tracks[k], options.window) : defined.status();
      continue;
    }
    if (frames >= 0 && tracks[k]->frameCount() != frames) {
      const Status mismatch(StatusCode::InvalidArgument,
                            "tracks of " + std::to_string(frames) + " and " +
                                std::to_string(tracks[k]->frameCount()) +
                                " frames cannot be compared pair by pair",
                            Location{.field = "track " + tracks[k]->name()});
      for (auto& result : results)
        result = mismatch;
      return results;
    }
    frames = tracks[k]->frameCount();
    if (common.empty()) {
      common = defined->defined;
    } else {
      std::vector<std::uint8_t> narrowed(common.size(), 0);
      bool any = false;
      for (std::size_t t = 0; t < common.size(); ++t) {
        narrowed[t] = common[t] != 0 && defined->defined[t] != 0 ? 1 : 0;
        any = any || narrowed[t] != 0;
      }
      // A track that shares no pair with the ones before it would leave nothing to compare:
      // it is left out (with that reason) rather than emptying every mean.
      if (!any) {
        results[k] = Status(StatusCode::InvalidArgument,
                            "none of its " + std::to_string(defined->count) +
                                " whole frame pairs is whole in the tracks compared with it",
                            Location{.field = "track " + tracks[k]->name()});
        continue;
      }
      common = std::move(narrowed);
    }
    pairs[k] = std::move(defined).value();
  }
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    if (pairs[k]) results[k] = meanOver(*pairs[k], common, options.window);
  }
  return results;
}

}  // namespace segue
