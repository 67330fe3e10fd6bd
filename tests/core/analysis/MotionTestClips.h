#pragma once
// Articulated test motions with known structure: a Kinect v1 skeleton whose bones keep their
// rest lengths exactly, each joint turning by a seeded sum of two incommensurate sinusoids, so
// the motion never repeats within a test clip and any time offset between two samplings of it
// is recoverable.

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "RandomWalkTrack.h"
#include "segue/capture/SkeletonTrack.h"

namespace segue::test {

class ArticulatedMotion {
 public:
  explicit ArticulatedMotion(std::uint64_t seed, double amplitude = 1.0) {
    SeededRandom random(seed);
    const JointSet& joints = JointSet::kinectV1();
    for (int j = 0; j < joints.size(); ++j) {
      Channel channel;
      channel.axis =
          Eigen::Vector3d(random.normal(), random.normal(), random.normal()).normalized();
      // Arms swing widely, the spine and legs less.
      const Anatomy a = joints.joint(j).anatomy;
      const bool arm = a == Anatomy::ShoulderLeft || a == Anatomy::ElbowLeft ||
                       a == Anatomy::ShoulderRight || a == Anatomy::ElbowRight ||
                       a == Anatomy::WristLeft || a == Anatomy::WristRight;
      const double scale = amplitude * (arm ? 0.5 : 0.15);
      channel.amplitude[0] = scale * (0.5 + 0.5 * random.uniform());
      channel.amplitude[1] = scale * (0.3 + 0.3 * random.uniform());
      channel.frequency[0] = 0.6 + 1.2 * random.uniform();  // rad/s: a few seconds per swing
      channel.frequency[1] = 1.9 + 1.3 * random.uniform();
      channel.phase[0] = 6.283185307179586 * random.uniform();
      channel.phase[1] = 6.283185307179586 * random.uniform();
      channels_.push_back(channel);
    }
  }

  // Rest offsets from each joint's parent, camera optical frame (+y down), facing the camera.
  static const std::vector<Eigen::Vector3d>& restOffsets() {
    static const std::vector<Eigen::Vector3d> offsets = {
        {0.0, 0.0, 2.5},    {0.0, -0.20, 0.0}, {0.0, -0.25, 0.0}, {0.0, -0.20, 0.0},
        {0.18, 0.03, 0.0},  {0.0, 0.28, 0.0},  {0.0, 0.25, 0.0},  {0.0, 0.08, 0.0},
        {-0.18, 0.03, 0.0}, {0.0, 0.28, 0.0},  {0.0, 0.25, 0.0},  {0.0, 0.08, 0.0},
        {0.10, 0.05, 0.0},  {0.0, 0.42, 0.0},  {0.0, 0.40, 0.0},  {0.0, 0.05, -0.10},
        {-0.10, 0.05, 0.0}, {0.0, 0.42, 0.0},  {0.0, 0.40, 0.0},  {0.0, 0.05, -0.10}};
    return offsets;
  }

  // Joint positions at time t (seconds); `handOffset` is added to the elbow angles' phase so a
  // clip can be made whose arms are held differently.
  void pose(double t, std::vector<Eigen::Vector3f>& out, double armPhaseOffset = 0.0) const {
    const JointSet& joints = JointSet::kinectV1();
    const auto& offsets = restOffsets();
    std::vector<Eigen::Quaterniond> global(static_cast<std::size_t>(joints.size()));
    std::vector<Eigen::Vector3d> position(static_cast<std::size_t>(joints.size()));
    out.resize(static_cast<std::size_t>(joints.size()));
    for (int j = 0; j < joints.size(); ++j) {
      const Channel& c = channels_[static_cast<std::size_t>(j)];
      const Anatomy a = joints.joint(j).anatomy;
      const double extra =
          (a == Anatomy::ElbowLeft || a == Anatomy::ElbowRight) ? armPhaseOffset : 0.0;
      const double angle = c.amplitude[0] * std::sin(c.frequency[0] * t + c.phase[0] + extra) +
                           c.amplitude[1] * std::sin(c.frequency[1] * t + c.phase[1]);
      const Eigen::Quaterniond local(Eigen::AngleAxisd(angle, c.axis));
      const int parent = joints.parent(j);
      const auto index = static_cast<std::size_t>(j);
      if (parent < 0) {
        global[index] = local;
        // The body sways a little as a whole.
        position[index] = offsets[index] + Eigen::Vector3d(0.05 * std::sin(0.7 * t), 0.0,
                                                           0.04 * std::sin(0.45 * t + 1.0));
      } else {
        const auto p = static_cast<std::size_t>(parent);
        global[index] = global[p] * local;
        position[index] = position[p] + global[p] * offsets[index];
      }
      out[index] = position[index].cast<float>();
    }
  }

 private:
  struct Channel {
    Eigen::Vector3d axis;
    double amplitude[2];
    double frequency[2];
    double phase[2];
  };
  std::vector<Channel> channels_;
};

// `frames` frames of `motion`, frame f at motion time (f + startFrame) / fps; timestamps f / fps.
// `noiseMetres` adds seeded Gaussian jitter per joint and axis.
inline SkeletonTrack sampleMotion(const ArticulatedMotion& motion, const std::string& name,
                                  std::int64_t frames, double startFrame = 0.0, double fps = 30.0,
                                  double noiseMetres = 0.0, std::uint64_t noiseSeed = 7,
                                  double armPhaseOffset = 0.0) {
  SkeletonTrack track(name, TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  track.reserve(frames);
  SeededRandom random(noiseSeed);
  std::vector<Eigen::Vector3f> positions;
  const std::vector<TrackingState> states(20, TrackingState::Tracked);
  const std::vector<float> confidences(20, 1.0F);
  for (std::int64_t f = 0; f < frames; ++f) {
    motion.pose((static_cast<double>(f) + startFrame) / fps, positions, armPhaseOffset);
    if (noiseMetres > 0.0) {
      for (auto& p : positions) {
        for (int axis = 0; axis < 3; ++axis)
          p[axis] += static_cast<float>(noiseMetres * random.normal());
      }
    }
    track.appendFrame(static_cast<double>(f) / fps, positions, states, confidences);
  }
  return track;
}

// Two takes of one motion with sensor jitter, 240 frames each at 30 Hz: the first plays motion
// time 0..8 s, the second 4..8 s then 0..4 s, so transitions exist both ways and form cycles.
inline std::pair<SkeletonTrack, SkeletonTrack> twoTakesOfOneMotion() {
  const ArticulatedMotion motion(7);
  SkeletonTrack first = sampleMotion(motion, "sensor", 240, 0.0, 30.0, 0.002, 1);
  const SkeletonTrack late = sampleMotion(motion, "late", 120, 120.0, 30.0, 0.002, 2);
  const SkeletonTrack early = sampleMotion(motion, "early", 120, 0.0, 30.0, 0.002, 3);
  SkeletonTrack second("sensor", TrackRole::Sensor, first.jointSetPtr());
  for (const SkeletonTrack* half : {&late, &early}) {
    for (std::int64_t f = 0; f < half->frameCount(); ++f) {
      second.appendFrame(static_cast<double>(second.frameCount()) / 30.0, half->positions(f),
                         half->states(f), half->confidences(f));
    }
  }
  return {std::move(first), std::move(second)};
}

// Frames [first, first + count) of `source` as a new track with timestamps from 0.
inline SkeletonTrack sliceTrack(const SkeletonTrack& source, const std::string& name,
                                std::int64_t first, std::int64_t count, double fps = 30.0) {
  SkeletonTrack track(name, source.role(), source.jointSetPtr());
  for (std::int64_t f = 0; f < count; ++f) {
    track.appendFrame(static_cast<double>(f) / fps, source.positions(first + f),
                      source.states(first + f), source.confidences(first + f));
  }
  return track;
}

}  // namespace segue::test
