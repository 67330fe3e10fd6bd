// Real-time budget of the transition engine: one pose sampled from three active layers on a
// 25-joint skeleton (Kinect v2), against a frame budget of 33 ms (target: well under 20 us).
// Clips are procedural (every joint swinging sinusoidally), so nothing is read from disk.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "segue/animation/Animator.h"
#include "segue/skeleton/Rig.h"

namespace segue {
namespace {

std::shared_ptr<const Rig> kinectV2Rig() {
  const JointSet& set = JointSet::kinectV2();
  std::vector<Eigen::Vector3f> offsets(static_cast<std::size_t>(set.size()),
                                       Eigen::Vector3f::Zero());
  for (int j = 1; j < set.size(); ++j) {
    // Any fixed-length skeleton will do for timing: alternate bones along -y and +-x.
    offsets[static_cast<std::size_t>(j)] =
        j % 3 == 0 ? Eigen::Vector3f(0.0F, -0.2F, 0.0F)
                   : Eigen::Vector3f(j % 2 == 0 ? 0.15F : -0.15F, 0.05F, 0.0F);
  }
  auto shared = std::shared_ptr<const JointSet>(&set, [](const JointSet*) {});
  return std::make_shared<const Rig>(Rig::create(shared, std::move(offsets)).value());
}

std::shared_ptr<const Clip> swingClip(const std::shared_ptr<const Rig>& rig, const char* name,
                                      float frequency, double seconds) {
  const int n = rig->jointCount();
  std::vector<LocalPose> poses;
  for (int f = 0; f <= static_cast<int>(seconds * 30.0); ++f) {
    const float t = static_cast<float>(f) / 30.0F;
    LocalPose pose = LocalPose::identity(n);
    pose.rootTranslation = Eigen::Vector3f(0.0F, 0.0F, 2.5F);
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3f axis =
          Eigen::Vector3f(std::sin(j * 1.3F), std::cos(j * 0.7F), 0.5F).normalized();
      pose.localRotations[static_cast<std::size_t>(j)] = Eigen::Quaternionf(
          Eigen::AngleAxisf(0.6F * std::sin(frequency * t + static_cast<float>(j)), axis));
    }
    poses.push_back(pose);
  }
  return std::make_shared<const Clip>(Clip::fromPoses(name, rig, 30.0, poses).value());
}

std::shared_ptr<const ClipLibrary> library() {
  static const std::shared_ptr<const ClipLibrary> shared = [] {
    auto rig = kinectV2Rig();
    std::vector<std::shared_ptr<const Clip>> clips{swingClip(rig, "greeting", 4.0F, 3.0),
                                                   swingClip(rig, "hurray", 3.0F, 2.5),
                                                   swingClip(rig, "handshake", 5.0F, 3.0)};
    return std::make_shared<const ClipLibrary>(ClipLibrary::fromClips(rig, clips).value());
  }();
  return shared;
}

// greeting, cross-fading to hurray, blended with handshake: three layers between t = 0.6
// and t = 1.5.
Animator threeLayers(PoseSpace space) {
  Animator animator(library(), AnimatorOptions{.poseSpace = space});
  (void)animator.play(0.0, 0);
  (void)animator.crossFade(0.5, 1, 2.0);
  (void)animator.blend(0.6, 2, 0.5, 2.0);
  return animator;
}

void checkThreeLayers(const Animator& animator, benchmark::State& state) {
  std::vector<LayerState> layers(8);
  for (double t = 0.7; t < 1.5; t += 0.1) {
    if (animator.layers(t, layers) != 3) state.SkipWithError("expected three active layers");
  }
}

void BM_SampleLocalPoseThreeLayers(benchmark::State& state) {
  const Animator animator = threeLayers(PoseSpace::LocalRotations);
  checkThreeLayers(animator, state);
  AnimatorScratch scratch = animator.makeScratch();
  LocalPose pose = LocalPose::identity(animator.rig().jointCount());
  double t = 0.7;
  for (auto _ : state) {
    animator.sample(t, pose, scratch);
    benchmark::DoNotOptimize(pose.localRotations.data());
    t = t < 1.45 ? t + 0.001 : 0.7;
  }
}
BENCHMARK(BM_SampleLocalPoseThreeLayers);

void BM_SamplePositionsThreeLayers(benchmark::State& state) {
  // Rotation blend plus forward kinematics: what a viewer draws.
  const Animator animator = threeLayers(PoseSpace::LocalRotations);
  checkThreeLayers(animator, state);
  AnimatorScratch scratch = animator.makeScratch();
  std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(animator.rig().jointCount()));
  double t = 0.7;
  for (auto _ : state) {
    animator.samplePositions(t, positions, scratch);
    benchmark::DoNotOptimize(positions.data());
    t = t < 1.45 ? t + 0.001 : 0.7;
  }
}
BENCHMARK(BM_SamplePositionsThreeLayers);

void BM_SamplePositionSpaceBlendThreeLayers(benchmark::State& state) {
  const Animator animator = threeLayers(PoseSpace::Positions);
  checkThreeLayers(animator, state);
  AnimatorScratch scratch = animator.makeScratch();
  std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(animator.rig().jointCount()));
  double t = 0.7;
  for (auto _ : state) {
    animator.samplePositions(t, positions, scratch);
    benchmark::DoNotOptimize(positions.data());
    t = t < 1.45 ? t + 0.001 : 0.7;
  }
}
BENCHMARK(BM_SamplePositionSpaceBlendThreeLayers);

void BM_SampleInertialized(benchmark::State& state) {
  Animator animator(library());
  (void)animator.play(0.0, 0);
  (void)animator.inertialize(1.0, 1, 0.1);
  AnimatorScratch scratch = animator.makeScratch();
  LocalPose pose = LocalPose::identity(animator.rig().jointCount());
  double t = 1.0;
  for (auto _ : state) {
    animator.sample(t, pose, scratch);
    benchmark::DoNotOptimize(pose.localRotations.data());
    t = t < 1.4 ? t + 0.001 : 1.0;
  }
}
BENCHMARK(BM_SampleInertialized);

void BM_SampleSplineSwitch(benchmark::State& state) {
  Animator animator(library());
  (void)animator.play(0.0, 0);
  (void)animator.splineSwitch(1.0, 1, 1.0 / 30.0);
  AnimatorScratch scratch = animator.makeScratch();
  LocalPose pose = LocalPose::identity(animator.rig().jointCount());
  double t = 1.0;
  for (auto _ : state) {
    animator.sample(t, pose, scratch);
    benchmark::DoNotOptimize(pose.localRotations.data());
    t = t < 1.13 ? t + 0.0005 : 1.0;
  }
}
BENCHMARK(BM_SampleSplineSwitch);

void BM_RigSolvePositions(benchmark::State& state) {
  const auto lib = library();
  const Rig& rig = lib->rig();
  LocalPose pose = LocalPose::identity(rig.jointCount());
  lib->clip(0).sample(1.0, pose);
  const std::vector<Eigen::Vector3f> positions = rig.toPositions(pose);
  std::vector<Eigen::Quaternionf> globals(static_cast<std::size_t>(rig.jointCount()));
  LocalPose solved = LocalPose::identity(rig.jointCount());
  for (auto _ : state) {
    rig.toLocalPose(positions, solved, globals);
    benchmark::DoNotOptimize(solved.localRotations.data());
  }
}
BENCHMARK(BM_RigSolvePositions);

}  // namespace
}  // namespace segue

BENCHMARK_MAIN();
