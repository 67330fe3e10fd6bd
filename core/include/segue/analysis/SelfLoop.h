#pragma once
// Self-loops: where a clip can jump from a later frame back to an earlier one and play on as if
// nothing happened, so that one recorded motion repeats for as long as wanted.
//
// Two rules are offered on the same DistMotion (the motion-graph paper eq. 3):
// - Paper (001 §3.2): among pairs (p, q) with DistMotion below the threshold and a loop at least
//   minLoopSeconds long, the one minimising W(p, q) * DistMotion(p, q), W = |(p - q) / frames|^2.
//   W favours short loops so strongly that the winner is the shortest loop allowed, which on real
//   captures lies in a pause (a still pose matches itself a moment later).
// - Repetition (the default): the motion's own period is read from the self-similarity (the lag
//   at which the mean DistMotion along the diagonal band has its first strong minimum), then the
//   best-matching pair about one period apart whose loop covers motion, not a still pause. On
//   repetitive captures the loop spans one repetition.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/capture/Capture.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

enum class SelfLoopRule : std::uint8_t { Paper, Repetition };
const char* toString(SelfLoopRule rule);  // "paper", "repetition"
std::optional<SelfLoopRule> selfLoopRuleFromString(std::string_view text);

struct SelfLoopOptions {
  SelfLoopRule rule = SelfLoopRule::Repetition;
  int window = parameter_defaults::kSimilarityWindow;  // N of DistMotion
  double threshold =
      parameter_defaults::kSelfLoopThreshold;  // DistMotion below this (metres summed over the
                                               // feature points: 0.5 is 10 cm per point for the
                                               // default five)
  double minLoopSeconds =
      parameter_defaults::kSelfLoopMinSeconds;  // both rules: W -> 0 as p -> q, so the paper rule
                                                // needs a floor

  // Repetition rule only.
  // Chosen leave-one-person-out on the MSRC-12 development people (docs/motion-graph.md).
  double maxPeriodSeconds =
      parameter_defaults::kSelfLoopMaxPeriodSeconds;  // longest repetition looked for (people pause
                                                      // between repetitions: MSRC-12 has tag
                                                      // intervals up to 13 s)
  double periodTolerance = 0.05;     // loop length within period * (1 +- tolerance)
  double strongMinimum = 0.2;        // the period is the first candidate within this fraction
                                     // of the way from the lowest candidate to the median
  double minRepetitionDepth = 0.05;  // a candidate lies this fraction below the profile's
                                     // highest value at shorter lags (noise gives none)
  double submultipleMargin = 0.15;   // an earlier candidate at 1/2 or 1/3 of the chosen lag
                                     // within this fraction above it is the period instead
  double pauseSpeedFraction = 0.2;   // a frame is still when its feature speed is below this
                                     // fraction of the clip's 90th-percentile speed
  double minMovingFraction = 0.25;   // of the loop's frames that must be moving (a loop inside
                                     // a long still stretch matches itself perfectly)

  int tileSize = 512;  // of the streamed similarity computation (SimilarityOptions::tileSize)
  Status validate() const;
};

struct SelfLoop {
  std::int64_t from = 0;    // q: the later frame, where playback jumps back
  std::int64_t to = 0;      // p: the earlier frame it continues from
  float cost = 0.0F;        // DistMotion(p, q)
  std::int64_t length = 0;  // q - p, frames
  double lengthSeconds = 0.0;
  double weightedCost = 0.0;   // W(p, q) * DistMotion(p, q): what the paper rule minimises
  double periodFrames = 0.0;   // repetition rule: the period found (0 for the paper rule)
  std::string note;            // repetition rule: what the user should know (an ambiguous period)
  SelfLoopOptions parameters;  // that produced this loop
};

// The self-loop of one clip by options.rule. NotFound when no pair satisfies the rule (no pair
// below the threshold, or no repetition in the clip); InvalidArgument for bad options or a clip
// too short for the window and minimum length. `fps` converts the seconds parameters to frames.
Result<SelfLoop> detectSelfLoop(const PoseFeatures& clip, double fps,
                                const SelfLoopOptions& options,
                                const ProgressReporter& progress = {});

struct PeriodCandidate {
  std::int64_t lag = 0;
  double meanDistMotion = 0.0;  // of the smoothed profile at that lag
};
// What the repetition rule reads the period from: for each lag L = 0 .. maxLag, the mean of the
// defined DistMotion(p, p + L) over p (NaN where none is defined).
struct LagProfile {
  std::vector<double> meanDistMotion;
  std::vector<PeriodCandidate> candidates;  // deep local minima, by lag
  std::int64_t periodFrames = 0;            // the first strong candidate; 0 if none
  // Set when the first strong candidate was a multiple of an earlier, nearly as low one, which
  // was taken as the period instead (the loop's note says so).
  std::optional<PeriodCandidate> multipleCandidate;
};
Result<LagProfile> computeLagProfile(const PoseFeatures& clip, double fps,
                                     const SelfLoopOptions& options,
                                     const ProgressReporter& progress = {});

// Feature speed per frame, DistPose(t, t + 1) * fps in metres per second summed over the feature
// points (the last frame repeats the one before; NaN where either frame is invalid).
std::vector<float> featureSpeed(const PoseFeatures& clip, double fps);

// Tagged repetitions (MSRC-12 action points, a capture's markers): the median interval between
// consecutive markers in frames, the period a loop over one repetition has; nullopt with fewer
// than two markers.
std::optional<double> medianMarkerInterval(std::span<const FrameMarker> markers);

}  // namespace segue
