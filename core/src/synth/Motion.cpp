#include "segue/synth/Motion.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "segue/synth/Random.h"

namespace segue {
namespace {

constexpr double kDeg = M_PI / 180.0;

constexpr std::array<MotionInfo, 10> kCatalogue{{
    {MotionKind::StretchingArms, "stretching_arms", "001", 4.2,
     "arms rise forward to overhead, a stretch up, arms come down"},
    {MotionKind::SpreadingArmsKneesBent, "spreading_arms_knees_bent", "001", 3.2,
     "feet wide, arms spread sideways to horizontal while the knees bend and the hips sink"},
    {MotionKind::SwingingArms, "swinging_arms", "001", 2.0,
     "both arms swing forward to shoulder height and back behind the hips, knees giving"},
    {MotionKind::DeepBreathing, "deep_breathing", "001", 6.5,
     "arms rise slowly sideways to overhead, palms up, chest lifting, and sink again"},
    {MotionKind::Ready, "ready", "000", 4.5,
     "hands together in front of the belly, weight shifting from foot to foot"},
    {MotionKind::Greeting, "greeting", "000", 3.2,
     "from ready, the right hand rises beside the head, waves three times, returns"},
    {MotionKind::Hurray, "hurray", "000", 2.6,
     "from ready, both hands shoot up into a V, shake, and come back"},
    {MotionKind::Handshake, "handshake", "000", 3.0,
     "from ready, the right hand reaches forward, pumps three times, withdraws"},
    {MotionKind::TurningSide, "turning_side", "-", 5.0,
     "turns a quarter to the left, right side to the camera and the left arm behind the body, "
     "swings the arms, turns back"},
    {MotionKind::Crouching, "crouching", "-", 4.0,
     "crouches down, hips back and low, trunk leaning forward, arms reaching forward, stands up"},
}};

}  // namespace

std::span<const MotionInfo> motionCatalogue() {
  return kCatalogue;
}

const MotionInfo& motionInfo(MotionKind kind) {
  for (const MotionInfo& info : kCatalogue) {
    if (info.kind == kind) return info;
  }
  return kCatalogue.front();
}

std::optional<MotionKind> motionFromName(std::string_view name) {
  for (const MotionInfo& info : kCatalogue) {
    if (name == info.name) return info.kind;
  }
  return std::nullopt;
}

Status MotionVariation::validate() const {
  auto bad = [](const std::string& what) { return Status(StatusCode::InvalidArgument, what); };
  if (!(tempoSpread >= 0.0 && tempoSpread <= 0.3)) return bad("tempo spread must be in 0..0.3");
  if (!(amplitudeSpread >= 0.0 && amplitudeSpread <= 0.3)) {
    return bad("amplitude spread must be in 0..0.3");
  }
  if (!(styleSpread >= 0.0 && styleSpread <= 3.0)) return bad("style spread must be in 0..3");
  if (!(pauseProbability >= 0.0 && pauseProbability <= 1.0)) {
    return bad("pause probability must be in 0..1");
  }
  if (!(pauseMinSeconds >= 0.0 && pauseMaxSeconds >= pauseMinSeconds && pauseMaxSeconds <= 30.0)) {
    return bad("pauses need 0 <= min <= max <= 30 s");
  }
  if (!(leadInSeconds >= 0.0 && leadInSeconds <= 30.0)) return bad("lead-in must be in 0..30 s");
  if (!(idleSwayMetres >= 0.0 && idleSwayMetres <= 0.05)) {
    return bad("idle sway must be in 0..0.05 m");
  }
  return Status::ok();
}

MotionTimeline MotionTimeline::build(MotionKind kind, double durationSeconds,
                                     const MotionVariation& variation, std::uint64_t seed) {
  MotionTimeline timeline;
  timeline.kind_ = kind;
  timeline.variation_ = variation;
  Xoshiro256 rng(streamSeed(seed, SynthStream::Timeline));
  const double period = motionInfo(kind).periodSeconds;

  double t = 0.0;
  const double leadIn = variation.leadInSeconds * rng.uniform(0.6, 1.4);
  if (leadIn > 0.0) {
    timeline.segments_.push_back({0.0, leadIn, false, -1, 1.0, {}});
    t = leadIn;
  }
  int index = 0;
  // Clamping the draws at 2.5 sigma keeps every repetition recognisably the same exercise.
  while (t < durationSeconds) {
    MotionSegment repetition;
    repetition.startSeconds = t;
    repetition.durationSeconds = period * (1.0 + rng.clampedNormal(variation.tempoSpread, 2.5));
    repetition.repetition = true;
    repetition.repetitionIndex = index++;
    repetition.amplitude = 1.0 + rng.clampedNormal(variation.amplitudeSpread, 2.5);
    for (double& s : repetition.style)
      s = rng.clampedNormal(1.0, 2.5);
    timeline.segments_.push_back(repetition);
    t += repetition.durationSeconds;
    if (rng.uniform() < variation.pauseProbability) {
      const double pause = rng.uniform(variation.pauseMinSeconds, variation.pauseMaxSeconds);
      if (pause > 0.0) {
        timeline.segments_.push_back({t, pause, false, -1, 1.0, {}});
        t += pause;
      }
    }
  }
  if (timeline.segments_.empty()) timeline.segments_.push_back({0.0, 1.0, false, -1, 1.0, {}});

  Xoshiro256 idle(streamSeed(seed, SynthStream::IdleMotion));
  for (double& phase : timeline.idlePhases_)
    phase = idle.uniform(0.0, 2.0 * M_PI);
  return timeline;
}

std::vector<double> MotionTimeline::repetitionStarts(double durationSeconds) const {
  std::vector<double> starts;
  for (const MotionSegment& segment : segments_) {
    if (segment.repetition && segment.startSeconds < durationSeconds) {
      starts.push_back(segment.startSeconds);
    }
  }
  return starts;
}

const MotionSegment& MotionTimeline::segmentAt(double seconds) const {
  // Segments are sorted by start; find the last one starting at or before t.
  auto it = std::upper_bound(segments_.begin(), segments_.end(), seconds,
                             [](double t, const MotionSegment& s) { return t < s.startSeconds; });
  if (it == segments_.begin()) return segments_.front();
  return *(it - 1);
}

PoseAngles MotionTimeline::pose(const BodyModel& body, double seconds) const {
  const MotionSegment& segment = segmentAt(seconds);
  PoseAngles angles =
      segment.repetition
          ? motionRepetitionPose(body, kind_,
                                 (seconds - segment.startSeconds) / segment.durationSeconds,
                                 segment, variation_.styleSpread)
          : motionBasePose(body, kind_);

  // Idle layer: hips sway on two incommensurate slow frequencies, the chest breathes, the head
  // drifts. Always on, so no two frames are exactly alike, as with a real person.
  const auto& ph = idlePhases_;
  const double sway = variation_.idleSwayMetres;
  const double t = seconds;
  angles.rootOffset.x() += sway * (0.6 * std::sin(2.0 * M_PI * 0.21 * t + ph[0]) +
                                   0.4 * std::sin(2.0 * M_PI * 0.37 * t + ph[1]));
  angles.rootOffset.z() += 0.6 * sway * std::sin(2.0 * M_PI * 0.17 * t + ph[2]);
  const double swayShare = sway / 0.008;  // the angular parts scale with the sway setting
  angles.spineFlexion += swayShare * 0.6 * kDeg * std::sin(2.0 * M_PI * 0.25 * t + ph[3]);
  angles.neckTurn += swayShare * 2.0 * kDeg * std::sin(2.0 * M_PI * 0.11 * t + ph[4]);
  angles.neckFlexion += swayShare * 1.5 * kDeg * std::sin(2.0 * M_PI * 0.07 * t + ph[5]);
  return angles;
}

}  // namespace segue
