// Binding a person's cloud to its skeleton and posing it (docs/cloud-animation.md): one frame of
// the synthetic body at 640 x 480, down-sampled to the 2 cm voxel grid (~2,000 points) or at
// full resolution (~20,000 points).

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "segue/skinning/CloudBinding.h"
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/skinning/WalkClouds.h"
#include "segue/synth/BodyKinematics.h"

namespace segue {
namespace {

struct Frame {
  PersonCloudSequence clouds;
  SkeletonTrack skeleton{"bench", TrackRole::GroundTruth, sharedJointSet(JointSet::kinectV1())};
  std::vector<Eigen::Vector3f> from, to;
};

std::vector<Eigen::Vector3f> cameraJoints(const BodyModel& body, const PoseAngles& angles) {
  BodyPose pose;
  poseBody(body, angles, pose);
  std::vector<Eigen::Vector3f> joints;
  for (const Eigen::Vector3d& j : pose.joints) {
    joints.emplace_back(static_cast<float>(-j.x()), static_cast<float>(1.0 - j.y()),
                        static_cast<float>(2.2 - j.z()));
  }
  return joints;
}

const Frame& frame(double leaf) {
  static std::map<double, std::unique_ptr<Frame>> frames;
  auto& entry = frames[leaf];
  if (entry) return *entry;
  entry = std::make_unique<Frame>();
  const BodyModel body = BodyModel::create({}).value();
  const Intrinsics intrinsics{
      .width = 640, .height = 480, .fx = 525, .fy = 525, .cx = 319.5, .cy = 239.5};
  PoseAngles a = restPose(body), b = a;
  b.left.flexion = 0.4;
  b.right.abduction = 0.6;
  b.spineTwist = 0.1;
  entry->from = cameraJoints(body, a);
  entry->to = cameraJoints(body, b);
  // Each forearm and shank a centimetre longer, as a smoothed skeleton may make them.
  for (const int end : {SynthJoint::WristLeft, SynthJoint::WristRight, SynthJoint::AnkleLeft,
                        SynthJoint::AnkleRight}) {
    const auto e = static_cast<std::size_t>(end);
    const Eigen::Vector3f longer = 0.01F * (entry->to[e] - entry->to[e - 1]).normalized();
    entry->to[e] += longer;
    entry->to[e + 1] += longer;
  }
  const SyntheticBodyClouds render(body, intrinsics, leaf);
  entry->clouds.append(render.truthAt(entry->from).value().cloud, FrameSegmentation::Ok);
  const std::vector<TrackingState> states(20, TrackingState::Tracked);
  const std::vector<float> confidences(20, 1.0F);
  entry->skeleton.appendFrame(0.0, entry->from, states, confidences);
  return *entry;
}

double leafOf(const benchmark::State& state) {
  return state.range(0) == 0 ? 0.0 : 0.02;
}

void BM_BindFrame(benchmark::State& state) {
  const Frame& f = frame(leafOf(state));
  for (auto _ : state) {
    auto binding = bindCloudSequence(f.clouds, f.skeleton, {});
    benchmark::DoNotOptimize(binding);
  }
  state.counters["points"] = static_cast<double>(f.clouds.pointCount());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(f.clouds.pointCount()));
}
BENCHMARK(BM_BindFrame)->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond);

void poseFrame(benchmark::State& state, SkinningMethod method, bool stretchBones) {
  const Frame& f = frame(leafOf(state));
  const CloudBinding binding = bindCloudSequence(f.clouds, f.skeleton, {}).value();
  std::vector<BoneMotion> motions;
  std::vector<Eigen::Vector3f> out;
  for (auto _ : state) {
    boneMotions(JointSet::kinectV1(), f.from, f.to, motions, stretchBones);
    out.clear();
    skinPoints(f.clouds.xs(0), f.clouds.ys(0), f.clouds.zs(0), binding.influences(0), motions,
               method, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = static_cast<double>(f.clouds.pointCount());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(f.clouds.pointCount()));
}
void BM_PoseFrameDualQuaternion(benchmark::State& state) {
  poseFrame(state, SkinningMethod::DualQuaternion, false);
}
void BM_PoseFrameLinear(benchmark::State& state) {
  poseFrame(state, SkinningMethod::Linear, false);
}
// The `to` pose's forearms and shanks are a centimetre longer (frame()).
void BM_PoseFrameDualQuaternionStretched(benchmark::State& state) {
  poseFrame(state, SkinningMethod::DualQuaternion, true);
}
void BM_PoseFrameLinearStretched(benchmark::State& state) {
  poseFrame(state, SkinningMethod::Linear, true);
}
BENCHMARK(BM_PoseFrameDualQuaternion)->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_PoseFrameLinear)->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_PoseFrameDualQuaternionStretched)
    ->Arg(0)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_PoseFrameLinearStretched)
    ->Arg(0)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

void BM_SeamJump(benchmark::State& state) {
  const Frame& f = frame(leafOf(state));
  const auto a = f.clouds.points(0);
  auto b = a;
  for (auto& p : b)
    p.x() += 0.005F;
  for (auto _ : state)
    benchmark::DoNotOptimize(chamferDistance(a, b));
  state.counters["points"] = static_cast<double>(a.size());
}
BENCHMARK(BM_SeamJump)->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond);

// A long walk's measures: a 30-frame clip of the 2 cm grid body played over and over (a
// self-loop every 30 frames, three frames smoothed each side), measured without truth. Memory
// is what this watches (run it alone under /usr/bin/time -v): measuring holds a few frames at a
// time, not the walk.
void BM_MeasureWalk(benchmark::State& state) {
  const Frame& f = frame(0.02);
  constexpr std::int64_t kClipFrames = 30;
  const std::int64_t walkFrames = state.range(0);
  PersonCloudSequence clouds;
  SkeletonTrack skeleton("clip", TrackRole::GroundTruth, sharedJointSet(JointSet::kinectV1()));
  const std::vector<TrackingState> states(20, TrackingState::Tracked);
  const std::vector<float> confidences(20, 1.0F);
  for (std::int64_t c = 0; c < kClipFrames; ++c) {
    clouds.append(f.clouds.points(0), FrameSegmentation::Ok);
    skeleton.appendFrame(static_cast<double>(c) / 30.0, f.from, states, confidences);
  }
  const CloudBinding binding = bindCloudSequence(clouds, skeleton, {}).value();
  GraphWalk walk;
  // Posing reads the smoothed track and the seams only.
  StitchedWalk stitched{
      .raw = skeleton,
      .smoothed = SkeletonTrack("walk", TrackRole::GroundTruth, skeleton.jointSetPtr()),
      .seams = {}};
  for (std::int64_t t = 0; t < walkFrames; t += kClipFrames) {
    if (!walk.segments.empty()) {
      walk.connections.push_back({.kind = EdgeKind::SelfLoop, .cost = 0.0F});
      stitched.seams.push_back({.frame = t - 1,
                                .connection = static_cast<int>(walk.segments.size()) - 1,
                                .replacedEachSide = 3,
                                .jointsSmoothed = 20});
    }
    walk.segments.push_back({.clip = 0, .firstFrame = 0, .lastFrame = kClipFrames - 1});
    for (std::int64_t c = 0; c < kClipFrames; ++c) {
      // Frames next to a seam are posed onto the other pose, as smoothing would move them.
      const bool nearSeam = c < 3 || c >= kClipFrames - 3;
      stitched.smoothed.appendFrame(static_cast<double>(t + c) / 30.0, nearSeam ? f.to : f.from,
                                    states, confidences);
    }
  }
  const auto animation =
      WalkCloudAnimation::create(walk, stitched, {{"clip", &clouds, &binding, &skeleton}},
                                 {.blend = SeamBlend::None})
          .value();
  for (auto _ : state) {
    auto measures = measureWalkClouds(animation, {});
    benchmark::DoNotOptimize(measures);
  }
  state.counters["frames"] = static_cast<double>(animation.frameCount());
  state.counters["points"] = static_cast<double>(f.clouds.pointCount());
}
BENCHMARK(BM_MeasureWalk)->Arg(300)->Arg(3000)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace segue

BENCHMARK_MAIN();
