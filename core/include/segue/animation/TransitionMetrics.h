#pragma once
// Artifact metrics of a transition, measured on the joint positions the viewer sees over a
// window around the trigger (docs/transition-lab.md gives the definitions and units):
// - bounce: the largest change of any joint's velocity between consecutive samples (m/s);
//   a plain switch shows up as a huge value, a smooth motion as acceleration x sample period;
// - jerk energy: mean over joints of the integral of |third derivative|^2 (m^2/s^5);
// - bone-length error: the largest |bone length - rest length| (m): zero on the rig, not in
//   the position-space blend;
// - foot sliding: horizontal travel of a foot while it should stay planted (m). A foot should
//   stay planted when it is near the floor and slow in the source (as if it had gone on) and
//   in the target (as if it played alone);
// - naturalness: distance from each sample to the nearest frame of the real captures, as the
//   mean over joints of root-relative distances (m); mean and maximum over the window.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "segue/animation/Clip.h"
#include "segue/util/Status.h"

namespace segue {

struct ArtifactParameters {
  double preWindow = 0.2;   // s of the window before the trigger
  double postMargin = 0.2;  // s after the transition's own length
  // An inertialized switch counts as lasting this many half-lives.
  double inertializationHalfLives = 5.0;
  double footHeightTolerance = 0.05;  // m above the floor
  double footSpeedTolerance = 0.15;   // m/s
  double floorPercentile = 0.98;      // of the feet's depth below the body: the floor level
  Status validate() const;
};

struct ArtifactMetrics {
  double windowStart = 0.0;
  double windowEnd = 0.0;
  std::int64_t samples = 0;
  double bounce = 0.0;
  double jerkEnergy = 0.0;
  double boneLengthError = 0.0;
  double footSliding = 0.0;
  std::int64_t plantedSamples = 0;  // foot samples that should stay planted
  double naturalnessMean = 0.0;
  double naturalnessMax = 0.0;
};

// Every frame of every clip of a library, root-relative, for nearest-frame distances.
class PoseDatabase {
 public:
  explicit PoseDatabase(const ClipLibrary& library);
  std::int64_t size() const { return frames_; }
  // Mean over joints of |(p_j - p_root) - (q_j - q_root)| to the nearest stored frame.
  double nearestDistance(std::span<const Eigen::Vector3f> positions) const;

 private:
  int joints_ = 0;
  std::int64_t frames_ = 0;
  std::vector<Eigen::Vector3f> relative_;
};

// The floor and the feet: which joints are feet, which way is up, where the floor is per clip.
class FootContact {
 public:
  FootContact(const ClipLibrary& library, const ArtifactParameters& parameters);
  int footCount() const { return static_cast<int>(feet_.size()); }
  int footJoint(int foot) const { return feet_[static_cast<std::size_t>(foot)]; }
  const Eigen::Vector3f& up() const { return up_; }
  // Height of a foot above clip `clip`'s floor (m).
  float heightAboveFloor(int clip, const Eigen::Vector3f& foot) const;
  // Whether `foot` is planted in `clip` at clip time `clipTime` (the clip playing alone).
  bool planted(int clip, double clipTime, int foot) const;

 private:
  const ClipLibrary* library_;
  ArtifactParameters parameters_;
  std::vector<int> feet_;
  Eigen::Vector3f up_ = Eigen::Vector3f(0.0F, -1.0F, 0.0F);
  std::vector<float> floorLevel_;                   // per clip: the floor's height along up
  std::vector<std::vector<std::uint8_t>> planted_;  // per clip: frames x feet
};

// Metrics of one window: `positions` holds samples x joints at `sampleRate`; `planted` holds
// samples x feet (1: that foot should stay planted), or is empty.
ArtifactMetrics measureArtifacts(std::span<const Eigen::Vector3f> positions, double sampleRate,
                                 double windowStart, const Rig& rig,
                                 std::span<const std::uint8_t> planted, const FootContact& feet,
                                 const PoseDatabase& database);

}  // namespace segue
