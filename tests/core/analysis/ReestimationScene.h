#pragma once
// A synthetic capture for re-estimation tests and benchmarks: a person raising and lowering
// the arms in repetitions (tempo and amplitude vary), the person's visible surface as points
// (what segmentation would keep), the true skeleton, and a sensor skeleton that jitters and,
// in runs of frames, goes wrong the way a Kinect tracker does (an arm collapsed onto the body,
// legs swapped, the skeleton shifted). Deterministic in its seed; no std distributions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "segue/analysis/FitAccuracy.h"
#include "segue/capture/SkeletonTrack.h"

namespace segue::test {

class SceneRandom {
 public:
  explicit SceneRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {  // splitmix64
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {  // Box-Muller, written out
    const double u = std::max(uniform(), 1e-300);
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * uniform());
  }

 private:
  std::uint64_t state_;
};

struct SceneOptions {
  std::int64_t frames = 600;
  double fps = 30.0;
  int pointsPerFrame = 1200;
  double errorRunProbability = 0.015;  // chance per frame that a run of sensor errors starts
  int errorRunMin = 4, errorRunMax = 30;
  double jitterMetres = 0.01;
  double lostProbability = 0.0;  // chance per frame that the sensor reports nothing
  double personDistance = 2.5;
  std::uint64_t seed = 7;
};

struct Scene {
  SkeletonTrack truth{"truth", TrackRole::GroundTruth, sharedJointSet(JointSet::kinectV1())};
  SkeletonTrack sensor{"sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1())};
  std::vector<PointSet> clouds;
  std::vector<bool> corrupted;  // frames where the sensor went wrong on purpose
  std::vector<PointSetView> views() const {
    std::vector<PointSetView> v;
    for (const auto& c : clouds)
      v.push_back(c.view());
    return v;
  }
};

namespace scene_detail {

// Kinect v1 joints of the arms-raising motion at time t (camera optical frame).
inline void truePose(double t, double period, double amplitude, double personZ,
                     std::vector<Eigen::Vector3f>& joints) {
  joints.assign(20, Eigen::Vector3f::Zero());
  const double phase = std::fmod(t, period) / period;
  const double lift = amplitude * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * phase));
  const double sway = 0.01 * std::sin(0.7 * t);
  auto at = [&](double x, double y, double z) {
    return Eigen::Vector3f(static_cast<float>(x + sway), static_cast<float>(y),
                           static_cast<float>(personZ + z));
  };
  joints[0] = at(0, 0.05, 0);       // HipCenter
  joints[1] = at(0, -0.22, 0.01);   // Spine
  joints[2] = at(0, -0.47, 0.0);    // ShoulderCenter
  joints[3] = at(0, -0.68, -0.01);  // Head
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;  // left arm on +x (the person faces the camera)
    const double angle = 0.15 + (side == 0 ? lift : 0.8 * lift) * 2.6;  // from hanging to raised
    const Eigen::Vector3f shoulder = at(s * 0.19, -0.44, 0.0);
    const Eigen::Vector3f dir(static_cast<float>(s * std::sin(angle)),
                              static_cast<float>(std::cos(angle)), 0.0F);
    const int base = side == 0 ? 4 : 8;
    joints[static_cast<std::size_t>(base)] = shoulder;
    joints[static_cast<std::size_t>(base + 1)] = shoulder + 0.28F * dir;
    joints[static_cast<std::size_t>(base + 2)] = shoulder + 0.53F * dir;
    joints[static_cast<std::size_t>(base + 3)] = shoulder + 0.61F * dir;
    const int leg = side == 0 ? 12 : 16;
    joints[static_cast<std::size_t>(leg)] = at(s * 0.1, 0.1, 0);
    joints[static_cast<std::size_t>(leg + 1)] = at(s * 0.11, 0.52, -0.02);
    joints[static_cast<std::size_t>(leg + 2)] = at(s * 0.11, 0.92, 0.0);
    joints[static_cast<std::size_t>(leg + 3)] = at(s * 0.11, 0.97, -0.1);
  }
}

// Points on the camera-facing half of a capsule around segment a-b.
inline void sampleCapsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius,
                          int count, SceneRandom& random, PointSet& out) {
  const Eigen::Vector3f axis = b - a;
  const Eigen::Vector3f u = axis.normalized();
  Eigen::Vector3f side = u.cross(Eigen::Vector3f::UnitZ());
  if (side.norm() < 1e-3F) side = Eigen::Vector3f::UnitX();
  side.normalize();
  const Eigen::Vector3f front = u.cross(side).z() < 0 ? u.cross(side) : -u.cross(side);
  for (int i = 0; i < count; ++i) {
    const auto t = static_cast<float>(random.uniform());
    const auto phi =
        static_cast<float>(random.uniform(-0.5 * std::numbers::pi, 0.5 * std::numbers::pi));
    const Eigen::Vector3f p =
        a + t * axis + radius * (std::cos(phi) * front + std::sin(phi) * side);
    out.x.push_back(p.x());
    out.y.push_back(p.y());
    out.z.push_back(p.z());
  }
}

}  // namespace scene_detail

inline Scene makeScene(const SceneOptions& o) {
  using namespace scene_detail;
  Scene scene;
  SceneRandom random(o.seed);
  // Repetitions: each with its own period and amplitude.
  std::vector<double> starts{0.0}, periods, amplitudes;
  const double duration = static_cast<double>(o.frames) / o.fps;
  while (starts.back() < duration + 5.0) {
    periods.push_back(random.uniform(2.6, 3.6));
    amplitudes.push_back(random.uniform(0.75, 1.0));
    starts.push_back(starts.back() + periods.back());
  }
  std::vector<Eigen::Vector3f> joints, sensed(20);
  const std::vector<TrackingState> tracked(20, TrackingState::Tracked);
  const std::vector<TrackingState> lost(20, TrackingState::NotTracked);
  const std::vector<float> confident(20, 1.0F), none(20, 0.0F);
  int runLeft = 0, runKind = 0;
  // Capsules: bones with radii; torso and head as thick capsules.
  struct Part {
    int a, b;
    float radius;
    int share;
  };
  const Part parts[] = {{0, 2, 0.11F, 26},  {2, 3, 0.08F, 8},   {4, 5, 0.045F, 5},
                        {5, 6, 0.04F, 5},   {6, 7, 0.04F, 2},   {8, 9, 0.045F, 5},
                        {9, 10, 0.04F, 5},  {10, 11, 0.04F, 2}, {12, 13, 0.065F, 8},
                        {13, 14, 0.05F, 8}, {14, 15, 0.04F, 2}, {16, 17, 0.065F, 8},
                        {17, 18, 0.05F, 8}, {18, 19, 0.04F, 2}, {4, 8, 0.06F, 6}};
  int shares = 0;
  for (const Part& p : parts)
    shares += p.share;
  for (std::int64_t f = 0; f < o.frames; ++f) {
    const double t = static_cast<double>(f) / o.fps;
    std::size_t r = 0;
    while (starts[r + 1] <= t)
      ++r;
    truePose(t - starts[r], periods[r], amplitudes[r], o.personDistance, joints);
    scene.truth.appendFrame(t, joints, tracked, confident);

    SceneRandom frameRandom(o.seed * 1000003ULL + static_cast<std::uint64_t>(f));
    PointSet cloud;
    for (const Part& p : parts) {
      sampleCapsule(joints[static_cast<std::size_t>(p.a)], joints[static_cast<std::size_t>(p.b)],
                    p.radius, o.pointsPerFrame * p.share / shares, frameRandom, cloud);
    }
    scene.clouds.push_back(std::move(cloud));

    if (runLeft == 0 && random.uniform() < o.errorRunProbability) {
      runLeft = static_cast<int>(random.uniform(o.errorRunMin, o.errorRunMax + 1));
      runKind = static_cast<int>(random.uniform(0, 3));
    }
    for (int j = 0; j < 20; ++j) {
      sensed[static_cast<std::size_t>(j)] =
          joints[static_cast<std::size_t>(j)] +
          Eigen::Vector3f(static_cast<float>(o.jitterMetres * random.normal()),
                          static_cast<float>(o.jitterMetres * random.normal()),
                          static_cast<float>(o.jitterMetres * random.normal()));
    }
    const bool wrong = runLeft > 0;
    if (wrong) {
      --runLeft;
      if (runKind == 0) {  // the left arm collapsed onto the body
        for (int j = 5; j <= 7; ++j) {
          sensed[static_cast<std::size_t>(j)] =
              joints[1] + Eigen::Vector3f(0.05F * static_cast<float>(j - 4), 0.1F, -0.1F);
        }
      } else if (runKind == 1) {  // both arms hang while the person lifts them
        for (int j : {5, 6, 7, 9, 10, 11}) {
          const int shoulder = j < 8 ? 4 : 8;
          sensed[static_cast<std::size_t>(j)] =
              joints[static_cast<std::size_t>(shoulder)] +
              Eigen::Vector3f(0, 0.2F * static_cast<float>(j - shoulder), -0.05F);
        }
      } else {  // skeleton shifted sideways
        for (auto& p : sensed)
          p += Eigen::Vector3f(0.25F, 0.0F, 0.1F);
      }
    }
    scene.corrupted.push_back(wrong);
    if (o.lostProbability > 0 && random.uniform() < o.lostProbability) {
      scene.sensor.appendFrame(t, sensed, lost, none);
    } else {
      scene.sensor.appendFrame(t, sensed, tracked, confident);
    }
  }
  return scene;
}

}  // namespace segue::test
