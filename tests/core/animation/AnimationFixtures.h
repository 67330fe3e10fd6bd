#pragma once
// Procedural clips on a Kinect-proportioned rig: every joint swings sinusoidally with its own
// amplitude, frequency and phase drawn from a seed, so clips differ and are reproducible.

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "../skeleton/RigFixtures.h"
#include "segue/animation/Clip.h"

namespace segue::test {

inline std::shared_ptr<const Rig> sharedRig(const JointSet& set) {
  return std::make_shared<const Rig>(kinectLikeRig(set));
}

struct SwingMotion {
  float amplitude = 0.6F;  // radians, at most
  float frequency = 0.5F;  // Hz, at most
  std::uint64_t seed = 1;
  Eigen::Vector3f root = Eigen::Vector3f(0.0F, 0.0F, 2.5F);
  bool upperBodyOnly = false;  // pelvis and legs keep still: the feet stay planted
};

inline bool isLowerBody(Anatomy a) {
  using A = Anatomy;
  return a == A::Pelvis || a == A::HipLeft || a == A::HipRight || a == A::KneeLeft ||
         a == A::KneeRight || a == A::AnkleLeft || a == A::AnkleRight || a == A::FootLeft ||
         a == A::FootRight;
}

inline std::vector<LocalPose> swingPoses(const Rig& rig, double seconds, double fps,
                                         const SwingMotion& motion) {
  FixtureRandom random(motion.seed);
  const int n = rig.jointCount();
  std::vector<Eigen::Vector3f> axes;
  std::vector<float> amplitudes, frequencies, phases;
  for (int j = 0; j < n; ++j) {
    axes.push_back(random.unitVector());
    amplitudes.push_back(random.uniform(0.2F, 1.0F) * motion.amplitude);
    frequencies.push_back(random.uniform(0.3F, 1.0F) * motion.frequency);
    phases.push_back(random.uniform(0.0F, 6.283F));
  }
  const auto frames = static_cast<int>(std::lround(seconds * fps)) + 1;
  std::vector<LocalPose> poses;
  for (int f = 0; f < frames; ++f) {
    const auto t = static_cast<float>(f / fps);
    LocalPose pose = LocalPose::identity(n);
    pose.rootTranslation = motion.root + Eigen::Vector3f(0.02F * std::sin(t), 0, 0);
    for (int j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (motion.upperBodyOnly && isLowerBody(rig.jointSet().joint(j).anatomy)) continue;
      const float angle =
          amplitudes[ju] *
          std::sin(2.0F * std::numbers::pi_v<float> * frequencies[ju] * t + phases[ju]);
      pose.localRotations[ju] = Eigen::Quaternionf(Eigen::AngleAxisf(angle, axes[ju]));
    }
    poses.push_back(pose);
  }
  return poses;
}

inline std::shared_ptr<const Clip> swingClip(const std::string& name,
                                             const std::shared_ptr<const Rig>& rig, double seconds,
                                             const SwingMotion& motion, double fps = 30.0,
                                             WrapMode wrap = WrapMode::Clamp) {
  auto clip = Clip::fromPoses(name, rig, fps, swingPoses(*rig, seconds, fps, motion), wrap);
  return std::make_shared<const Clip>(std::move(clip).value());
}

// The paper's four animations, as procedural stand-ins of different lengths.
inline std::shared_ptr<const ClipLibrary> greetingsLibrary(
    const JointSet& set = JointSet::kinectV1(), WrapMode wrap = WrapMode::Clamp) {
  auto rig = sharedRig(set);
  std::vector<std::shared_ptr<const Clip>> clips{
      swingClip("ready", rig, 2.0, {.amplitude = 0.2F, .frequency = 0.3F, .seed = 1}, 30.0, wrap),
      swingClip("greeting", rig, 3.0, {.amplitude = 0.7F, .frequency = 0.8F, .seed = 2}, 30.0,
                wrap),
      swingClip("hurray", rig, 2.5, {.amplitude = 0.9F, .frequency = 0.6F, .seed = 3}, 30.0, wrap),
      swingClip("handshake", rig, 3.0, {.amplitude = 0.6F, .frequency = 1.0F, .seed = 4}, 30.0,
                wrap),
  };
  return std::make_shared<const ClipLibrary>(ClipLibrary::fromClips(rig, clips).value());
}

}  // namespace segue::test
