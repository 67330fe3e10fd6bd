// The joint-angle programme of each motion. Every repetition starts and ends in the motion's
// base pose, so repetitions and rests chain without jumps; the per-repetition amplitude and
// style draws only act while the body is away from the base pose.

#include <algorithm>
#include <array>
#include <cmath>

#include "segue/synth/Motion.h"

namespace segue {
namespace {

constexpr double kDeg = M_PI / 180.0;

// 0 below e0, 1 above e1, C2-continuous in between (Perlin's smootherstep).
double ease(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// Rises over [0, up], holds, falls over [down, 1]: how far a repetition is from its base pose.
double envelope(double phase, double up, double down) {
  return ease(0.0, up, phase) - ease(down, 1.0, phase);
}

// Oscillation of `cycles` periods inside [from, to], faded in and out so it starts and ends at
// rest.
double oscillation(double phase, double from, double to, double cycles) {
  if (phase <= from || phase >= to) return 0.0;
  const double local = (phase - from) / (to - from);
  const double window = std::sin(M_PI * local);
  return window * std::sin(2.0 * M_PI * cycles * local);
}

double lerp(double a, double b, double t) {
  return a + (b - a) * t;
}

ArmAngles lerp(const ArmAngles& a, const ArmAngles& b, double t) {
  return {lerp(a.abduction, b.abduction, t), lerp(a.flexion, b.flexion, t),
          lerp(a.twist, b.twist, t),         lerp(a.elbow, b.elbow, t),
          lerp(a.wrist, b.wrist, t),         lerp(a.clavicle, b.clavicle, t)};
}

ArmAngles readyArm() {
  // Hands meet in front of the belly: forearms forward, upper arms turned in.
  return {12.0 * kDeg, 8.0 * kDeg, -42.0 * kDeg, 85.0 * kDeg, 10.0 * kDeg, 0.0};
}

// Large overhead ranges are capped so a generous repetition does not go past vertical.
double capped(double amplitude, double peakDegrees, double maxDegrees) {
  return std::min(amplitude * peakDegrees, maxDegrees) * kDeg;
}

PoseAngles stretchingArms(PoseAngles pose, double phase, double amplitude, const double* style) {
  // Arms rise forward to overhead, the body stretches up while they are held there, and they
  // come down the same way.
  const double raise = envelope(phase, 0.38, 0.62);
  const double hold = oscillation(phase, 0.36, 0.64, 0.5);  // one half-wave: a single stretch
  const double flex = capped(amplitude, 168.0, 178.0);
  for (int side = 0; side < 2; ++side) {
    ArmAngles& arm = side == 0 ? pose.left : pose.right;
    const double asymmetry = (side == 0 ? 1.0 : -1.0) * 4.0 * kDeg * style[0];
    arm.flexion = (flex + asymmetry) * raise;
    arm.abduction = lerp(arm.abduction, 12.0 * kDeg, raise);
    arm.elbow = lerp(arm.elbow, (5.0 + 3.0 * style[1]) * kDeg, raise);
    arm.clavicle = 12.0 * kDeg * raise;
  }
  pose.spineFlexion = -6.0 * kDeg * amplitude * hold;
  pose.neckFlexion = -8.0 * kDeg * hold;
  return pose;
}

PoseAngles spreadingArmsKneesBent(PoseAngles pose, const BodyModel& body, double phase,
                                  double amplitude, const double* style) {
  // Arms spread sideways to horizontal while the knees bend and the hips sink and go back.
  const double w = envelope(phase, 0.42, 0.58);
  const double scale = body.parameters().heightMetres / 1.75;
  for (int side = 0; side < 2; ++side) {
    ArmAngles& arm = side == 0 ? pose.left : pose.right;
    arm.abduction = lerp(arm.abduction, (88.0 + 4.0 * style[1]) * amplitude * kDeg, w);
    arm.twist = 20.0 * kDeg * w;
    arm.elbow = lerp(arm.elbow, 4.0 * kDeg, w);
  }
  const double drop = 0.13 * scale * amplitude * (1.0 + 0.08 * style[0]);
  pose.rootOffset.y() -= drop * w;
  pose.rootOffset.z() -= 0.03 * scale * w;
  pose.lean = 9.0 * kDeg * w;
  pose.spineFlexion = -4.0 * kDeg * w;
  return pose;
}

PoseAngles swingingArms(PoseAngles pose, const BodyModel& body, double phase, double amplitude,
                        const double* style) {
  // Both arms swing forward to shoulder height and back behind the hips, knees giving a little
  // at each end of the swing.
  const double swing = std::sin(2.0 * M_PI * phase);
  const double ends = 0.5 * (1.0 - std::cos(4.0 * M_PI * phase));
  const double scale = body.parameters().heightMetres / 1.75;
  for (int side = 0; side < 2; ++side) {
    ArmAngles& arm = side == 0 ? pose.left : pose.right;
    const double asymmetry = 1.0 + (side == 0 ? 0.04 : -0.04) * style[0];
    arm.flexion = amplitude * asymmetry * (62.0 * swing + 18.0 * ends) * kDeg;
    arm.elbow += (8.0 + 3.0 * style[1]) * kDeg * ends;
  }
  pose.rootOffset.y() -= 0.035 * scale * amplitude * ends;
  pose.spineFlexion = 3.0 * kDeg * ends * (swing < 0.0 ? 1.0 : 0.3);
  return pose;
}

PoseAngles deepBreathing(PoseAngles pose, double phase, double amplitude, const double* style) {
  // Arms rise slowly sideways to overhead while breathing in, palms turning up, and sink while
  // breathing out; the chest lifts and the head tips back a little.
  const double raise = envelope(phase, 0.45, 0.55);
  const double top = capped(amplitude, 160.0, 172.0);
  for (int side = 0; side < 2; ++side) {
    ArmAngles& arm = side == 0 ? pose.left : pose.right;
    arm.abduction = lerp(arm.abduction, top + 3.0 * kDeg * style[0], raise);
    arm.flexion = (6.0 + 3.0 * style[1]) * kDeg * raise;
    arm.twist = 80.0 * kDeg * raise;
    arm.elbow = lerp(arm.elbow, 10.0 * kDeg, raise);
    arm.clavicle = 10.0 * kDeg * raise;
  }
  pose.spineFlexion = -5.0 * kDeg * raise;
  pose.neckFlexion = -6.0 * kDeg * raise;
  return pose;
}

PoseAngles ready(PoseAngles pose, const BodyModel& body, double phase, double amplitude,
                 const double* style) {
  // Waiting with the hands together: a slow weight shift from one foot to the other, the head
  // looking around a little, the hands fidgeting.
  const double shift = std::sin(2.0 * M_PI * phase);
  const double scale = body.parameters().heightMetres / 1.75;
  pose.rootOffset.x() += 0.018 * scale * amplitude * shift;
  pose.roll = -1.5 * kDeg * amplitude * shift;
  pose.spineLateral = 1.0 * kDeg * amplitude * shift;
  pose.neckTurn = 5.0 * kDeg * style[0] * std::sin(M_PI * phase);
  const double fidget = oscillation(phase, 0.3, 0.7, 1.0) * (3.0 + style[1]) * kDeg;
  pose.left.elbow += fidget;
  pose.right.elbow -= fidget;
  return pose;
}

PoseAngles greeting(PoseAngles pose, double phase, double amplitude, const double* style) {
  // The right hand comes up beside the head, waves three times and goes back.
  const double w = envelope(phase, 0.22, 0.80);
  const ArmAngles wave{
      (50.0 + 6.0 * style[0]) * kDeg, 25.0 * kDeg, 80.0 * kDeg, 95.0 * kDeg, 0.0, 6.0 * kDeg};
  pose.right = lerp(pose.right, wave, w);
  pose.right.elbow += 25.0 * kDeg * amplitude * oscillation(phase, 0.22, 0.80, 3.0);
  pose.left.twist += 12.0 * kDeg * w;  // the left hand drifts back to the belly
  pose.neckFlexion = -3.0 * kDeg * w;
  pose.spineLateral = (-2.0 + style[1]) * kDeg * w;
  return pose;
}

PoseAngles hurray(PoseAngles pose, const BodyModel& body, double phase, double amplitude,
                  const double* style) {
  // Both hands shoot up into a V, shake there, and come back to the ready pose.
  const double w = envelope(phase, 0.28, 0.62);
  const double shake = oscillation(phase, 0.28, 0.62, 2.0);
  const double scale = body.parameters().heightMetres / 1.75;
  for (int side = 0; side < 2; ++side) {
    ArmAngles& arm = side == 0 ? pose.left : pose.right;
    const ArmAngles up{capped(amplitude, 150.0, 168.0) + 4.0 * kDeg * style[side],
                       25.0 * kDeg,
                       20.0 * kDeg,
                       15.0 * kDeg,
                       0.0,
                       15.0 * kDeg};
    arm = lerp(arm, up, w);
    arm.elbow += 8.0 * kDeg * shake;
  }
  pose.spineFlexion = -5.0 * kDeg * w;
  pose.neckFlexion = -10.0 * kDeg * w;
  pose.rootOffset.y() -= 0.02 * scale * shake * shake;
  return pose;
}

PoseAngles handshake(PoseAngles pose, double phase, double amplitude, const double* style) {
  // The right hand reaches forward at waist height, pumps three times, and withdraws; the body
  // leans toward the partner.
  const double w = envelope(phase, 0.25, 0.75);
  const ArmAngles reach{10.0 * kDeg, (48.0 + 4.0 * style[0]) * kDeg,
                        0.0,         (38.0 + 4.0 * style[1]) * kDeg,
                        -5.0 * kDeg, 0.0};
  pose.right = lerp(pose.right, reach, w);
  pose.right.flexion += 6.0 * kDeg * amplitude * oscillation(phase, 0.25, 0.75, 3.0);
  pose.left.twist += 15.0 * kDeg * w;  // the left hand falls back toward the belly
  pose.left.elbow -= 20.0 * kDeg * w;
  pose.lean = 4.0 * kDeg * w;
  pose.spineFlexion = 3.0 * kDeg * w;
  pose.neckFlexion = 2.0 * kDeg * w;
  return pose;
}

PoseAngles turningSide(PoseAngles pose, double phase, double amplitude, const double* style) {
  // The person steps round a quarter turn to the left, so the right side faces the camera and
  // the left arm is behind the trunk; while turned the arms swing forward and back twice (the
  // near arm in the image plane, the far one mostly hidden), then the person turns back.
  const double turn = envelope(phase, 0.25, 0.75);
  const double angle = std::min(amplitude * (90.0 + 4.0 * style[0]), 100.0) * kDeg * turn;
  pose.yaw = angle;
  pose.stanceTurn = angle;
  const double swing = oscillation(phase, 0.3, 0.7, 2.0);
  for (int side = 0; side < 2; ++side) {
    ArmAngles& arm = side == 0 ? pose.left : pose.right;
    const double mirror = side == 0 ? -1.0 : 1.0;  // the arms swing in opposition, as in walking
    arm.flexion = mirror * (35.0 + 5.0 * style[1]) * kDeg * swing;
    arm.elbow += 10.0 * kDeg * std::abs(swing);
  }
  pose.neckTurn = -15.0 * kDeg * turn;  // the head stays half turned toward the camera
  return pose;
}

PoseAngles crouching(PoseAngles pose, const BodyModel& body, double phase, double amplitude,
                     const double* style) {
  // Down into a crouch with the heels on the floor: hips back and low, knees bent past a right
  // angle, trunk leaning forward, arms reaching forward for balance; a pause at the bottom,
  // then up again.
  const double w = envelope(phase, 0.4, 0.6);
  const double scale = body.parameters().heightMetres / 1.75;
  const double depth = std::min(amplitude * (1.0 + 0.05 * style[0]), 1.1);
  pose.rootOffset.y() -= 0.36 * scale * depth * w;
  pose.rootOffset.z() -= 0.12 * scale * depth * w;
  pose.lean = 28.0 * kDeg * depth * w;
  pose.spineFlexion = (12.0 + 3.0 * style[1]) * kDeg * w;
  pose.neckFlexion = -20.0 * kDeg * w;  // eyes stay on the camera
  for (int side = 0; side < 2; ++side) {
    ArmAngles& arm = side == 0 ? pose.left : pose.right;
    arm.flexion = (105.0 + 4.0 * style[2]) * kDeg * w;  // the trunk leans, so about level
    arm.elbow = lerp(arm.elbow, 15.0 * kDeg, w);
  }
  return pose;
}

}  // namespace

PoseAngles motionBasePose(const BodyModel& body, MotionKind kind) {
  PoseAngles pose = restPose(body);
  switch (kind) {
    case MotionKind::SpreadingArmsKneesBent:
      pose.stanceHalfWidth = 0.11 * body.parameters().heightMetres;  // feet wide apart
      pose.toeOut = 15.0 * kDeg;
      pose.rootOffset.y() = -standingDropForStance(body, pose.stanceHalfWidth);
      break;
    case MotionKind::Ready:
    case MotionKind::Greeting:
    case MotionKind::Hurray:
    case MotionKind::Handshake:
      pose.left = readyArm();
      pose.right = readyArm();
      break;
    default:
      break;
  }
  return pose;
}

PoseAngles motionRepetitionPose(const BodyModel& body, MotionKind kind, double phase,
                                const MotionSegment& segment, double styleSpread) {
  const PoseAngles base = motionBasePose(body, kind);
  const double a = segment.amplitude;
  std::array<double, 4> style{};
  for (std::size_t i = 0; i < style.size(); ++i)
    style[i] = segment.style[i] * styleSpread;
  const double* s = style.data();
  phase = std::clamp(phase, 0.0, 1.0);
  switch (kind) {
    case MotionKind::StretchingArms:
      return stretchingArms(base, phase, a, s);
    case MotionKind::SpreadingArmsKneesBent:
      return spreadingArmsKneesBent(base, body, phase, a, s);
    case MotionKind::SwingingArms:
      return swingingArms(base, body, phase, a, s);
    case MotionKind::DeepBreathing:
      return deepBreathing(base, phase, a, s);
    case MotionKind::Ready:
      return ready(base, body, phase, a, s);
    case MotionKind::Greeting:
      return greeting(base, phase, a, s);
    case MotionKind::Hurray:
      return hurray(base, body, phase, a, s);
    case MotionKind::Handshake:
      return handshake(base, phase, a, s);
    case MotionKind::TurningSide:
      return turningSide(base, phase, a, s);
    case MotionKind::Crouching:
      return crouching(base, body, phase, a, s);
  }
  return base;
}

}  // namespace segue
