#include "segue/analysis/SelfLoop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <string>

#include "segue/analysis/SimilarityMatrix.h"
#include "segue/util/NumberText.h"

namespace segue {
namespace {

struct Candidate {
  double score = std::numeric_limits<double>::infinity();  // what the rule minimises
  std::int64_t p = -1;
  std::int64_t q = -1;
  float distance = 0.0F;
  // Lower score first, then the earlier pair, so the answer does not depend on tile order.
  bool betterThan(const Candidate& other) const {
    if (score != other.score) return score < other.score;
    if (p != other.p) return p < other.p;
    return q < other.q;
  }
};

// A return must also dip this share of the match threshold below the departure (1 cm per feature
// point at the defaults): a still pose's sensor noise gives relative dips, not absolute ones.
constexpr double kMinReturnDip = 0.1;

std::int64_t framesOf(double seconds, double fps) {
  return static_cast<std::int64_t>(std::ceil(seconds * fps - 1e-9));
}

// Longest loop the clip can hold: DistMotion is defined for p, q in [N - 1, frames - N - 1].
std::int64_t longestLag(const PoseFeatures& clip, int window) {
  return clip.frameCount() - 2 * static_cast<std::int64_t>(window);
}

Status checkClip(const PoseFeatures& clip, double fps, const SelfLoopOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (!plausibleFrameRate(fps)) {
    return Status(StatusCode::InvalidArgument,
                  "frame rate must lie in (0, 10000], got " + std::to_string(fps));
  }
  SEGUE_RETURN_IF_ERROR(validateDistMotionInputs(clip, clip, options.window));
  const std::int64_t minimum = std::max<std::int64_t>(1, framesOf(options.minLoopSeconds, fps));
  if (longestLag(clip, options.window) < minimum) {
    return Status(StatusCode::InvalidArgument,
                  "clip '" + clip.name() + "' has " + std::to_string(clip.frameCount()) +
                      " frames: too short for a loop of at least " + std::to_string(minimum) +
                      " frames with window N = " + std::to_string(options.window));
  }
  return Status::ok();
}

SimilarityOptions similarityOptions(const SelfLoopOptions& options, std::int64_t maxLag) {
  SimilarityOptions similarity;
  similarity.window = options.window;
  similarity.tileSize = options.tileSize;
  similarity.maxLag = maxLag;
  return similarity;
}

// Visits the pairs p <= q of the self-similarity with lag in [minLag, maxLag], feeding each
// defined DistMotion to `consider(local, p, q, distance)`, which updates a per-tile Candidate;
// the best of all tiles is returned.
template <typename Consider>
Result<Candidate> bestPair(const PoseFeatures& clip, const SelfLoopOptions& options,
                           std::int64_t minLag, std::int64_t maxLag,
                           const ProgressReporter& progress, Consider&& consider) {
  Candidate best;
  std::mutex mutex;
  const Status status = visitSimilarityTiles(
      clip, clip, similarityOptions(options, maxLag), true,
      [&](const SimilarityTile& tile) {
        Candidate local;
        for (std::int64_t p = tile.rowBegin; p < tile.rowBegin + tile.rowCount; ++p) {
          const std::int64_t first = std::max(tile.colBegin, p + minLag);
          const std::int64_t last = std::min(tile.colBegin + tile.colCount - 1, p + maxLag);
          for (std::int64_t q = first; q <= last; ++q) {
            const float distance = tile.at(p, q);
            if (distance < options.threshold) consider(local, p, q, distance);  // NaN fails
          }
        }
        std::lock_guard lock(mutex);
        if (local.betterThan(best)) best = local;
      },
      progress);
  if (!status.isOk()) return status;
  return best;
}

SelfLoop makeLoop(const Candidate& best, const PoseFeatures& clip, double fps,
                  const SelfLoopOptions& options, double period) {
  SelfLoop loop;
  loop.from = best.q;
  loop.to = best.p;
  loop.cost = best.distance;
  loop.length = best.q - best.p;
  loop.lengthSeconds = static_cast<double>(loop.length) / fps;
  const double relative = static_cast<double>(loop.length) / static_cast<double>(clip.frameCount());
  loop.weightedCost = relative * relative * static_cast<double>(best.distance);
  loop.periodFrames = period;
  loop.parameters = options;
  return loop;
}

Result<SelfLoop> paperRule(const PoseFeatures& clip, double fps, const SelfLoopOptions& options,
                           const ProgressReporter& progress) {
  const std::int64_t minLag = std::max<std::int64_t>(1, framesOf(options.minLoopSeconds, fps));
  const double frames = static_cast<double>(clip.frameCount());
  Result<Candidate> best =
      bestPair(clip, options, minLag, longestLag(clip, options.window), progress,
               [frames](Candidate& local, std::int64_t p, std::int64_t q, float distance) {
                 const double relative = static_cast<double>(q - p) / frames;
                 const Candidate candidate{relative * relative * distance, p, q, distance};
                 if (candidate.betterThan(local)) local = candidate;
               });
  if (!best) return best.status();
  if (best->p < 0) {
    return Status(StatusCode::NotFound,
                  "no frame pair of '" + clip.name() + "' at least " + std::to_string(minLag) +
                      " frames apart has DistMotion below " + shortestText(options.threshold));
  }
  return makeLoop(*best, clip, fps, options, 0.0);
}

// Frames whose feature speed reaches options.pauseSpeedFraction of the clip's 90th-percentile
// speed: 1 moving, 0 still or invalid.
std::vector<char> movingFrames(const PoseFeatures& clip, double fps,
                               const SelfLoopOptions& options) {
  const std::vector<float> speed = featureSpeed(clip, fps);
  std::vector<double> finite;
  for (const float s : speed) {
    if (std::isfinite(s)) finite.push_back(s);
  }
  std::sort(finite.begin(), finite.end());
  const double still =
      finite.empty()
          ? 0.0
          : options.pauseSpeedFraction *
                finite[static_cast<std::size_t>(0.9 * static_cast<double>(finite.size() - 1))];
  std::vector<char> moving(speed.size(), 0);
  for (std::size_t t = 0; t < speed.size(); ++t)
    moving[t] = speed[t] >= still ? 1 : 0;  // NaN: 0
  return moving;
}

// When the period was taken at a half or a third of the lag the profile first pointed to, the
// loop may span one repetition or several (a person who changes tempo): say so with both.
std::string ambiguityNote(const LagProfile& profile) {
  if (!profile.multipleCandidate) return {};
  double chosenValue = 0.0;
  for (const PeriodCandidate& candidate : profile.candidates) {
    if (candidate.lag == profile.periodFrames) chosenValue = candidate.meanDistMotion;
  }
  char text[200];
  std::snprintf(text, sizeof text,
                "ambiguous period: %lld frames (mean DistMotion %.3f) or %lld frames (%.3f); "
                "the shorter is taken",
                static_cast<long long>(profile.periodFrames), chosenValue,
                static_cast<long long>(profile.multipleCandidate->lag),
                profile.multipleCandidate->meanDistMotion);
  return text;
}

// Median of the finite values (NaN when none).
double median(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2),
                   values.end());
  return values[values.size() / 2];
}

Result<SelfLoop> repetitionRule(const PoseFeatures& clip, double fps,
                                const SelfLoopOptions& options, const ProgressReporter& progress) {
  Result<LagProfile> profile = computeLagProfile(clip, fps, options, progress);
  if (!profile) return profile.status();
  const std::int64_t period = profile->periodFrames;
  if (period == 0) {
    std::string reason = "no repetition found in '" + clip.name() + "' between " +
                         shortestText(options.minLoopSeconds) + " s and " +
                         shortestText(options.maxPeriodSeconds) + " s";
    // Repetitions further apart than the longest period (people pausing between them): look
    // again over three times the range, only to say so.
    SelfLoopOptions longer = options;
    longer.maxPeriodSeconds = 3.0 * options.maxPeriodSeconds;
    Result<LagProfile> wider = computeLagProfile(clip, fps, longer, {});
    if (wider && wider->periodFrames > framesOf(options.maxPeriodSeconds, fps)) {
      const double seconds = static_cast<double>(wider->periodFrames) / fps;
      reason += ": it repeats about every " + shortestText(std::round(seconds * 10.0) / 10.0) +
                " s, beyond the longest period looked for (raise --max-period)";
    }
    return Status(StatusCode::NotFound, reason);
  }
  const std::int64_t minLag =
      std::max<std::int64_t>({1, framesOf(options.minLoopSeconds, fps),
                              static_cast<std::int64_t>(std::ceil(
                                  static_cast<double>(period) * (1.0 - options.periodTolerance)))});
  const std::int64_t maxLag = std::min<std::int64_t>(
      longestLag(clip, options.window),
      static_cast<std::int64_t>(
          std::floor(static_cast<double>(period) * (1.0 + options.periodTolerance))));

  // Loops must cover motion: count the moving frames so any span's share is O(1).
  const std::vector<char> isMoving = movingFrames(clip, fps, options);
  std::vector<std::int64_t> moving(isMoving.size() + 1, 0);
  for (std::size_t t = 0; t < isMoving.size(); ++t)
    moving[t + 1] = moving[t] + isMoving[t];

  const double minMoving = options.minMovingFraction;
  Result<Candidate> best = bestPair(
      clip, options, minLag, maxLag, progress,
      [&moving, minMoving](Candidate& local, std::int64_t p, std::int64_t q, float distance) {
        const auto movingCount = static_cast<double>(moving[static_cast<std::size_t>(q + 1)] -
                                                     moving[static_cast<std::size_t>(p)]);
        if (movingCount < minMoving * static_cast<double>(q - p + 1)) return;
        const Candidate candidate{static_cast<double>(distance), p, q, distance};
        if (candidate.betterThan(local)) local = candidate;
      });
  if (!best) return best.status();
  if (best->p < 0) {
    return Status(
        StatusCode::NotFound,
        "'" + clip.name() + "' repeats every " + std::to_string(period) +
            " frames, but no pair that far apart over moving frames has DistMotion below " +
            shortestText(options.threshold));
  }
  SelfLoop loop = makeLoop(*best, clip, fps, options, static_cast<double>(period));
  loop.note = ambiguityNote(*profile);
  return loop;
}

}  // namespace

const char* toString(SelfLoopRule rule) {
  switch (rule) {
    case SelfLoopRule::Paper:
      return "paper";
    case SelfLoopRule::Repetition:
      return "repetition";
  }
  return "repetition";
}

std::optional<SelfLoopRule> selfLoopRuleFromString(std::string_view text) {
  for (const SelfLoopRule rule : {SelfLoopRule::Paper, SelfLoopRule::Repetition}) {
    if (text == toString(rule)) return rule;
  }
  return std::nullopt;
}

Status SelfLoopOptions::validate() const {
  auto bad = [](const std::string& what) { return Status(StatusCode::InvalidArgument, what); };
  if (window < 1) return bad("window N must be at least 1");
  if (!(threshold > 0.0) || !std::isfinite(threshold)) return bad("threshold must be positive");
  if (!(minLoopSeconds > 0.0) || !std::isfinite(minLoopSeconds)) {
    return bad("minimum loop length must be positive");
  }
  if (!(maxPeriodSeconds > minLoopSeconds) || !std::isfinite(maxPeriodSeconds)) {
    return bad("longest period must exceed the minimum loop length");
  }
  if (!(periodTolerance >= 0.0 && periodTolerance <= 0.5)) {
    return bad("period tolerance must be in 0 .. 0.5");
  }
  if (!(strongMinimum > 0.0 && strongMinimum <= 1.0))
    return bad("strong minimum must be in (0, 1]");
  if (!(minRepetitionDepth >= 0.0 && minRepetitionDepth < 1.0)) {
    return bad("repetition depth must be in [0, 1)");
  }
  if (!(pauseSpeedFraction >= 0.0 && pauseSpeedFraction < 1.0)) {
    return bad("pause speed fraction must be in [0, 1)");
  }
  if (!(minMovingFraction >= 0.0 && minMovingFraction <= 1.0)) {
    return bad("moving fraction must be in [0, 1]");
  }
  SimilarityOptions similarity;
  similarity.window = window;
  similarity.tileSize = tileSize;
  return similarity.validate();
}

std::vector<float> featureSpeed(const PoseFeatures& clip, double fps) {
  const std::int64_t frames = clip.frameCount();
  std::vector<float> speed(static_cast<std::size_t>(frames),
                           std::numeric_limits<float>::quiet_NaN());
  for (std::int64_t t = 0; t + 1 < frames; ++t) {
    if (clip.frameValid(t) && clip.frameValid(t + 1)) {
      speed[static_cast<std::size_t>(t)] =
          static_cast<float>(static_cast<double>(distPose(clip, t, clip, t + 1)) * fps);
    }
  }
  if (frames >= 2) speed.back() = speed[speed.size() - 2];
  return speed;
}

Result<LagProfile> computeLagProfile(const PoseFeatures& clip, double fps,
                                     const SelfLoopOptions& options,
                                     const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(checkClip(clip, fps, options));
  const std::int64_t minLag = std::max<std::int64_t>(1, framesOf(options.minLoopSeconds, fps));
  const std::int64_t maxLag =
      std::min(longestLag(clip, options.window), framesOf(options.maxPeriodSeconds, fps));
  const auto lags = static_cast<std::size_t>(maxLag + 1);
  std::vector<double> sums(lags, 0.0);
  std::vector<std::int64_t> counts(lags, 0);
  std::mutex mutex;
  SEGUE_RETURN_IF_ERROR(visitSimilarityTiles(
      clip, clip, similarityOptions(options, maxLag), true,
      [&](const SimilarityTile& tile) {
        thread_local std::vector<double> localSums;
        thread_local std::vector<std::int64_t> localCounts;
        localSums.assign(lags, 0.0);
        localCounts.assign(lags, 0);
        for (std::int64_t p = tile.rowBegin; p < tile.rowBegin + tile.rowCount; ++p) {
          // q >= p only: the diagonal tile also holds the mirror half.
          const std::int64_t first = std::max(tile.colBegin, p);
          const std::int64_t last = std::min(tile.colBegin + tile.colCount - 1, p + maxLag);
          for (std::int64_t q = first; q <= last; ++q) {
            const float distance = tile.at(p, q);
            if (std::isnan(distance)) continue;
            localSums[static_cast<std::size_t>(q - p)] += distance;
            ++localCounts[static_cast<std::size_t>(q - p)];
          }
        }
        std::lock_guard lock(mutex);
        for (std::size_t lag = 0; lag < lags; ++lag) {
          sums[lag] += localSums[lag];
          counts[lag] += localCounts[lag];
        }
      },
      progress));

  LagProfile profile;
  profile.meanDistMotion.assign(lags, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t lag = 0; lag < lags; ++lag) {
    if (counts[lag] > 0) profile.meanDistMotion[lag] = sums[lag] / static_cast<double>(counts[lag]);
  }
  // Three-frame smoothing keeps sensor jitter from making false local minima.
  std::vector<double> smooth(lags, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t lag = 0; lag < lags; ++lag) {
    double sum = 0.0;
    int used = 0;
    for (std::size_t k = lag == 0 ? 0 : lag - 1; k <= std::min(lags - 1, lag + 1); ++k) {
      if (std::isfinite(profile.meanDistMotion[k])) {
        sum += profile.meanDistMotion[k];
        ++used;
      }
    }
    if (used > 0) smooth[lag] = sum / used;
  }
  // Candidates: local minima at or beyond the minimum loop that lie minRepetitionDepth below
  // the highest value at shorter lags. The profile rises from 0 at lag 0, returns low near the
  // period and again near its multiples; a slow drift over the take (the person turning or
  // stepping back) lifts later minima, so depth is read against what came before, not against
  // the median. Sensor noise alone gives a flat profile without candidates.
  // (kMinReturnDip keeps its millimetre dips out.)
  double top = 0.0;
  for (std::int64_t lag = 1; lag < maxLag; ++lag) {
    const double v = smooth[static_cast<std::size_t>(lag)];
    if (!std::isfinite(v)) continue;
    top = std::max(top, v);
    if (lag < minLag) continue;
    const double before = smooth[static_cast<std::size_t>(lag - 1)];
    const double after = smooth[static_cast<std::size_t>(lag + 1)];
    const bool deep = v <= (1.0 - options.minRepetitionDepth) * top &&
                      top - v >= kMinReturnDip * options.threshold;
    if (deep && !(before < v) && !(after < v)) profile.candidates.push_back({lag, v});
  }
  if (profile.candidates.empty()) return profile;
  // The period: the first candidate nearly as low as the lowest (within strongMinimum of the
  // way from the lowest to the profile's median), so a shallow early dip (half a gesture
  // matching itself mirrored) loses to the full repetition, and a multiple of the period never
  // wins over the period itself.
  std::vector<double> searched(smooth.begin() + minLag, smooth.end());
  const double middle = median(searched);
  double lowest = std::numeric_limits<double>::infinity();
  for (const PeriodCandidate& candidate : profile.candidates)
    lowest = std::min(lowest, candidate.meanDistMotion);
  const double strong = lowest + options.strongMinimum * std::max(0.0, middle - lowest);
  const PeriodCandidate* chosen = nullptr;
  for (const PeriodCandidate& candidate : profile.candidates) {
    if (candidate.meanDistMotion <= strong) {
      chosen = &candidate;
      break;
    }
  }
  if (chosen == nullptr) return profile;
  // A multiple of the period (two or three repetitions) is low too; when an earlier candidate
  // at a half or a third of the chosen lag is nearly as low, it is the period.
  for (const PeriodCandidate& earlier : profile.candidates) {
    if (earlier.lag >= chosen->lag) break;
    const double ratio = static_cast<double>(chosen->lag) / static_cast<double>(earlier.lag);
    const bool submultiple = (ratio >= 1.8 && ratio <= 2.2) || (ratio >= 2.7 && ratio <= 3.3);
    if (submultiple &&
        earlier.meanDistMotion <= chosen->meanDistMotion * (1.0 + options.submultipleMargin)) {
      profile.multipleCandidate = *chosen;
      chosen = &earlier;
      break;
    }
  }
  profile.periodFrames = chosen->lag;
  return profile;
}

Result<SelfLoop> detectSelfLoop(const PoseFeatures& clip, double fps,
                                const SelfLoopOptions& options, const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(checkClip(clip, fps, options));
  switch (options.rule) {
    case SelfLoopRule::Paper:
      return paperRule(clip, fps, options, progress);
    case SelfLoopRule::Repetition:
      return repetitionRule(clip, fps, options, progress);
  }
  return Status(StatusCode::InvalidArgument, "unknown self-loop rule");
}

std::optional<double> medianMarkerInterval(std::span<const FrameMarker> markers) {
  if (markers.size() < 2) return std::nullopt;
  std::vector<double> intervals;
  intervals.reserve(markers.size() - 1);
  for (std::size_t i = 1; i < markers.size(); ++i)
    intervals.push_back(static_cast<double>(markers[i].frame - markers[i - 1].frame));
  std::sort(intervals.begin(), intervals.end());
  const std::size_t n = intervals.size();
  return n % 2 == 1 ? intervals[n / 2] : 0.5 * (intervals[n / 2 - 1] + intervals[n / 2]);
}

}  // namespace segue
