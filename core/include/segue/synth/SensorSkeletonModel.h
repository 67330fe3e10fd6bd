#pragma once
// The skeleton a Kinect v1 would report for a synthetic person: the truth plus the sensor's
// typical errors. Small errors are always there (per-frame jitter, larger on hands and feet;
// a slow drift; joints pulled from the middle of the limb toward the surface the camera sees).
// Large errors come in runs of frames where a limb is badly wrong: a hand merging into the
// torso or head when near it, an arm collapsing when it points at the camera, a limb frozen
// while hidden behind the body, legs swapped or collapsed onto each other. Run joints are
// flagged Inferred. Rates rise with the poses that cause them, scaled by one severity.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "segue/capture/SkeletonTrack.h"
#include "segue/synth/BodyModel.h"
#include "segue/util/Status.h"

namespace segue {

enum class SensorLimb : std::uint8_t { LeftArm, RightArm, LeftLeg, RightLeg };
const char* toString(SensorLimb limb);

enum class SensorErrorMode : std::uint8_t {
  HandIntoTorso,  // hand, wrist (and a little of the elbow) sink into the torso
  HandIntoHead,   // the arm's end is taken for part of the head
  ArmCollapse,    // a foreshortened arm is seen short: wrist and hand fold onto the elbow
  LimbFreeze,     // a hidden limb keeps the position it had when it disappeared
  LegSwap,        // left and right knees, ankles, feet exchanged (covers both legs)
  LegCollapse,    // one leg drawn onto the other
};
const char* toString(SensorErrorMode mode);

struct SensorErrorRun {
  std::int64_t firstFrame = 0;
  std::int64_t lastFrame = 0;  // inclusive
  SensorLimb limb = SensorLimb::LeftArm;
  SensorErrorMode mode = SensorErrorMode::LimbFreeze;
  bool flaggedInferred = true;
};

struct SensorErrorParameters {
  // Scales the rates of bad runs and the size of jitter, drift and surface pull; 0 makes the
  // sensor track equal to the truth. 1 is a typical Kinect v1 session.
  double severity = 1.0;
  double jitterMetres = 0.004;  // per-frame sd on the torso; x1.2 shoulders/hips,
                                // x1.6 elbows/knees, x2 wrists/ankles, x2.6 hands/feet
  double driftMetres = 0.006;   // stationary sd of the slow wander (same joint scaling)
  double driftSeconds = 3.0;    // its correlation time
  double surfacePull = 0.45;    // share of the flesh depth a joint moves toward the camera
  double spontaneousRunsPerSecond = 0.04;  // per limb, whatever the pose
  double poseRunsPerSecond = 1.1;    // per limb, added in full when the pose is hard for the sensor
  double runMeanSeconds = 0.7;       // log-normal run length, clamped to 0.15..4 s
  double inferredProbability = 1.0;  // share of bad runs the tracker flags as inferred
  Status validate() const;
};

struct SensorSkeleton {
  SkeletonTrack track;
  std::vector<SensorErrorRun> runs;
};

// `truth` holds Kinect v1 joints in the camera frame; the result has the same frames and
// timestamps, role Sensor and name `name`.
SensorSkeleton makeSensorSkeleton(const SkeletonTrack& truth, const BodyModel& body,
                                  const SensorErrorParameters& parameters, std::uint64_t seed,
                                  std::string name = "sensor");

// How hard the pose of one frame is for the sensor, per limb, in [0, 1] (exposed for tests and
// documentation): contact with torso or head, hands together, limb hidden behind the body,
// limb pointing at the camera, knees bent or together.
struct LimbDifficulty {
  double torsoContact = 0.0;
  double headContact = 0.0;
  double hidden = 0.0;
  double pointing = 0.0;
  double legs = 0.0;
  double overall() const;
};
LimbDifficulty limbDifficulty(std::span<const Eigen::Vector3f> joints,
                              const std::vector<BodyPrimitive>& primitives, SensorLimb limb);

}  // namespace segue
