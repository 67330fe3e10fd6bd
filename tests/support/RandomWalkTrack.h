#pragma once
// Seeded random-walk skeleton tracks for tests and benchmarks of the similarity code: every
// joint of a Kinect v1 skeleton wanders by Gaussian steps around a standing pose. The generator
// is written out (xoshiro256** seeded by splitmix64, Box-Muller) so results do not depend on a
// standard library's distributions.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "segue/capture/SkeletonTrack.h"

namespace segue::test {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) {
    for (std::uint64_t& word : state_)
      word = splitmix64(seed);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17U;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  // Standard normal (Box-Muller; one of the pair is dropped for simplicity).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  static std::uint64_t splitmix64(std::uint64_t& x) {
    x += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = x;
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  static std::uint64_t rotl(std::uint64_t x, int k) {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }
  std::uint64_t state_[4];
};

// `frames` frames at 30 fps, all joints tracked; each joint takes steps of `stepMetres`
// standard deviation per axis and is pulled gently back towards its rest offset so the body
// keeps its shape over long walks.
inline SkeletonTrack randomWalkTrack(std::int64_t frames, std::uint64_t seed,
                                     double stepMetres = 0.02) {
  const JointSet& joints = JointSet::kinectV1();
  SkeletonTrack track("random walk " + std::to_string(seed), TrackRole::Sensor,
                      sharedJointSet(joints));
  track.reserve(frames);
  SeededRandom random(seed);
  const auto jointCount = static_cast<std::size_t>(joints.size());
  std::vector<Eigen::Vector3f> rest(jointCount);
  for (std::size_t j = 0; j < jointCount; ++j) {
    rest[j] = Eigen::Vector3f(static_cast<float>(0.3 * random.normal()),
                              static_cast<float>(0.4 * random.normal()),
                              static_cast<float>(2.5 + 0.1 * random.normal()));
  }
  std::vector<Eigen::Vector3f> position = rest;
  const std::vector<TrackingState> states(jointCount, TrackingState::Tracked);
  const std::vector<float> confidences(jointCount, 1.0F);
  for (std::int64_t f = 0; f < frames; ++f) {
    for (std::size_t j = 0; j < jointCount; ++j) {
      for (int axis = 0; axis < 3; ++axis) {
        const double pull = 0.01 * (rest[j][axis] - position[j][axis]);
        position[j][axis] += static_cast<float>(pull + stepMetres * random.normal());
      }
    }
    track.appendFrame(static_cast<double>(f) / 30.0, position, states, confidences);
  }
  return track;
}

}  // namespace segue::test
