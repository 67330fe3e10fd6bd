#pragma once
// The motions of the two papers as joint-angle programmes. A capture is a timeline of
// repetitions, each with its own tempo, amplitude and small style differences, with rests
// between some of them, as a person repeating an exercise does; repetitions are what make the
// self-loops of a motion graph exist.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "segue/synth/BodyKinematics.h"
#include "segue/util/Status.h"

namespace segue {

enum class MotionKind : std::uint8_t {
  // The motion-graph paper's gymnastic exercises.
  StretchingArms,
  SpreadingArmsKneesBent,
  SwingingArms,
  DeepBreathing,
  // The transition paper's interaction gestures, each from and back to the "ready" pose.
  Ready,
  Greeting,
  Hurray,
  Handshake,
  // Harder poses for the fit than either paper's: a limb hidden behind the body, deep bends.
  TurningSide,
  Crouching,
};

struct MotionInfo {
  MotionKind kind;
  const char* name;      // as on the command line and in recipes: "stretching_arms"
  const char* paper;     // "001" or "000"; "-" for motions of neither paper
  double periodSeconds;  // nominal duration of one repetition
  const char* description;
};

std::span<const MotionInfo> motionCatalogue();
const MotionInfo& motionInfo(MotionKind kind);
std::optional<MotionKind> motionFromName(std::string_view name);

struct MotionVariation {
  double tempoSpread = 0.08;       // standard deviation of a repetition's length / period
  double amplitudeSpread = 0.06;   // standard deviation of a repetition's amplitude
  double styleSpread = 1.0;        // scales the small per-repetition style differences
  double pauseProbability = 0.35;  // chance of a rest after a repetition
  double pauseMinSeconds = 0.4;
  double pauseMaxSeconds = 1.6;
  double leadInSeconds = 1.0;     // rest before the first repetition (randomised +-40%)
  double idleSwayMetres = 0.008;  // standing sway of the hips, always present
  Status validate() const;
};

struct MotionSegment {
  double startSeconds = 0.0;
  double durationSeconds = 0.0;
  bool repetition = false;  // false: a rest in the motion's base pose
  int repetitionIndex = -1;
  double amplitude = 1.0;
  std::array<double, 4> style{};  // standard normal draws, clamped to +-2.5
};

class MotionTimeline {
 public:
  // Segments from 0 until at least `durationSeconds`; deterministic in `seed`.
  static MotionTimeline build(MotionKind kind, double durationSeconds,
                              const MotionVariation& variation, std::uint64_t seed);

  MotionKind kind() const { return kind_; }
  const std::vector<MotionSegment>& segments() const { return segments_; }
  // Start times of the repetitions that begin before `durationSeconds`.
  std::vector<double> repetitionStarts(double durationSeconds) const;
  // The segment holding time t (the last one past the end).
  const MotionSegment& segmentAt(double seconds) const;

  // Joint angles at time t: the repetition (or rest) plus the idle sway every standing person
  // has.
  PoseAngles pose(const BodyModel& body, double seconds) const;

 private:
  MotionKind kind_ = MotionKind::Ready;
  MotionVariation variation_;
  std::vector<MotionSegment> segments_;
  std::array<double, 6> idlePhases_{};
};

// One repetition of `kind` at phase in [0, 1]: equals motionBasePose at 0 and 1.
PoseAngles motionRepetitionPose(const BodyModel& body, MotionKind kind, double phase,
                                const MotionSegment& segment, double styleSpread);
// The pose a motion starts from and rests in: arms hanging for 001, "ready" (hands together in
// front) for 000.
PoseAngles motionBasePose(const BodyModel& body, MotionKind kind);

}  // namespace segue
