#pragma once
// Poses and rigs for tests of the Rig and of the animation engine: a seeded generator (no
// std::*_distribution), random local poses, and a Kinect-proportioned rig.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "segue/skeleton/JointSet.h"
#include "segue/skeleton/Rig.h"

namespace segue::test {

// splitmix64: enough randomness for fixtures, identical on every platform.
class FixtureRandom {
 public:
  explicit FixtureRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  float uniform(float low, float high) {
    return low + (high - low) * static_cast<float>(uniform());
  }
  Eigen::Vector3f unitVector() {
    for (;;) {
      const Eigen::Vector3f v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      const float n = v.norm();
      if (n > 0.1F && n <= 1.0F) return v / n;
    }
  }
  // A rotation about a random axis by up to `maxRadians`.
  Eigen::Quaternionf rotation(float maxRadians) {
    return Eigen::Quaternionf(Eigen::AngleAxisf(uniform(-maxRadians, maxRadians), unitVector()));
  }

 private:
  std::uint64_t state_;
};

// Rest offsets with adult proportions in the canonical T-pose (optical frame: up = -y, the
// person's left = +x, forward = -z), for any of the built-in joint sets.
inline Eigen::Vector3f kinectLikeOffset(const JointSet& set, int joint) {
  using A = Anatomy;
  const Eigen::Vector3f up(0, -1, 0);
  const Eigen::Vector3f down(0, 1, 0);
  const Eigen::Vector3f forward(0, 0, -1);
  const Anatomy a = set.joint(joint).anatomy;
  const Anatomy parent = set.joint(set.parent(joint)).anatomy;
  auto side = [](bool left) { return Eigen::Vector3f(left ? 1.0F : -1.0F, 0, 0); };
  switch (a) {
    case A::SpineMid:
      return up * 0.25F;
    case A::SpineShoulder:
      return up * (parent == A::Pelvis ? 0.5F : 0.25F);
    case A::Neck:
      return up * 0.08F;
    case A::Head:
      return up * 0.15F;
    case A::ShoulderLeft:
    case A::ShoulderRight:
      return side(a == A::ShoulderLeft) * 0.18F + down * 0.03F;
    case A::ElbowLeft:
    case A::ElbowRight:
      return side(a == A::ElbowLeft) * 0.28F;
    case A::WristLeft:
    case A::WristRight:
      return side(a == A::WristLeft) * 0.25F;
    case A::HandLeft:
    case A::HandRight:
      return side(a == A::HandLeft) *
             (parent == A::ElbowLeft || parent == A::ElbowRight ? 0.3F : 0.08F);
    case A::HandTipLeft:
    case A::HandTipRight:
      return side(a == A::HandTipLeft) * 0.07F;
    case A::ThumbLeft:
    case A::ThumbRight:
      return forward * 0.05F + side(a == A::ThumbLeft) * 0.02F;
    case A::HipLeft:
    case A::HipRight:
      return side(a == A::HipLeft) * 0.08F + down * (parent == A::Pelvis ? 0.07F : 0.3F);
    case A::KneeLeft:
    case A::KneeRight:
      return down * 0.42F;
    case A::AnkleLeft:
    case A::AnkleRight:
      return down * 0.40F;
    case A::FootLeft:
    case A::FootRight:
      return parent == A::KneeLeft || parent == A::KneeRight ? Eigen::Vector3f(down * 0.4F)
                                                             : Eigen::Vector3f(forward * 0.12F);
    default:
      return up * 0.1F;
  }
}

inline Rig kinectLikeRig(const JointSet& set) {
  std::vector<Eigen::Vector3f> offsets(static_cast<std::size_t>(set.size()),
                                       Eigen::Vector3f::Zero());
  for (int j = 1; j < set.size(); ++j)
    offsets[static_cast<std::size_t>(j)] = kinectLikeOffset(set, j);
  auto shared = std::shared_ptr<const JointSet>(&set, [](const JointSet*) {});
  return std::move(Rig::create(shared, std::move(offsets))).value();
}

// A random pose: root somewhere 2-3 m in front of the camera, each joint turned by up to
// `maxRadians`.
inline LocalPose randomPose(FixtureRandom& random, int jointCount, float maxRadians) {
  LocalPose pose = LocalPose::identity(jointCount);
  pose.rootTranslation = Eigen::Vector3f(random.uniform(-0.3F, 0.3F), random.uniform(-0.2F, 0.2F),
                                         random.uniform(2.0F, 3.0F));
  for (auto& q : pose.localRotations)
    q = random.rotation(maxRadians);
  return pose;
}

}  // namespace segue::test
