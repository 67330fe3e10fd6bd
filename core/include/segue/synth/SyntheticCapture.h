#pragma once
// Synthetic captures with ground truth: a person performing one of the papers' motions in
// front of a Kinect v1-like camera. The capture holds the truth skeleton (role truth, name
// "truth"), a sensor-like skeleton (role sensor, name "sensor"), a marker at the first frame of
// every repetition (label "repetition") and depth frames rendered on demand. Everything follows
// from the SynthSpec and its seed.

#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "segue/capture/Capture.h"
#include "segue/synth/BodyKinematics.h"
#include "segue/synth/BodyModel.h"
#include "segue/synth/DepthRenderer.h"
#include "segue/synth/Motion.h"
#include "segue/synth/SensorSkeletonModel.h"
#include "segue/synth/StageGeometry.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

// Version of what synth generates from a spec; bump it whenever the same spec would produce
// different frames or tracks, so generated sample sessions know they are stale.
inline constexpr int kSynthFormatVersion = 1;

struct SynthSpec {
  std::string name;                        // capture name; empty: the motion's name
  std::string motion = "stretching_arms";  // a name from motionCatalogue()
  double durationSeconds = 20.0;
  std::uint64_t seed = 1;
  BodyParameters body;
  MotionVariation variation;
  CameraRig camera;
  StageLayout stage;
  DepthNoiseParameters depthNoise;
  SensorErrorParameters sensorErrors;
  // Also a colour image per frame from the depth camera's viewpoint (a Kinect recording with
  // registration on): clothes and skin by body part, floor and wall, shaded by incidence.
  bool colour = false;
  // Things between the camera and the person (none by default): in depth and colour, never in
  // the truth. The sensor skeleton does not see them (its errors are those of SensorErrors).
  std::vector<Occluder> occluders;

  Status validate() const;
  std::int64_t frameCount() const;  // duration x fps, rounded
  std::string captureName() const { return name.empty() ? motion : name; }
};

// The posed scene of every frame, computed on demand. Immutable and thread-safe.
class SynthScene {
 public:
  static Result<std::shared_ptr<const SynthScene>> create(const SynthSpec& spec);

  const SynthSpec& spec() const { return spec_; }
  const BodyModel& body() const { return body_; }
  const MotionTimeline& timeline() const { return timeline_; }
  const StageGeometry& stage() const { return stage_; }
  std::int64_t frameCount() const { return frameCount_; }
  double fps() const { return spec_.camera.fps; }

  // The body posed at `frame`, in the stage frame of BodyKinematics.h.
  void stagePose(std::int64_t frame, BodyPose& pose) const;
  // Truth joints at `frame` in the camera frame (Kinect v1 order, 20 entries).
  void truthJoints(std::int64_t frame, std::span<Eigen::Vector3d> out) const;
  // The flesh at `frame`, camera frame, as the renderer sees it.
  void bodyPrimitivesAt(std::int64_t frame, std::vector<BodyPrimitive>& out) const;
  // Floor then wall, camera frame.
  std::array<Plane, 2> planes() const { return {stage_.floor, stage_.wall}; }
  // The spec's occluders, camera frame, in the spec's order.
  std::span<const Solid> occluderSolids() const { return occluderSolids_; }
  // True when an occluder stands between the camera and the camera-frame point.
  bool hiddenByOccluder(const Eigen::Vector3d& point) const;

  // Renders one depth frame; the workspace keeps what was hit (see RenderWorkspace).
  Result<DepthFrame> renderFrame(std::int64_t frame, RenderWorkspace& workspace) const;
  Result<DepthFrame> renderFrame(std::int64_t frame) const;
  // The colour image of `frame`, registered to its depth pixels (same camera, exact scene).
  Result<ColourFrame> renderColour(std::int64_t frame, RenderWorkspace& workspace) const;

 private:
  SynthScene(SynthSpec spec, BodyModel body, MotionTimeline timeline, std::int64_t frames);
  // Poses the body at `frame` (into `primitives`), casts every ray into `workspace` and makes
  // `depth` with `noise`.
  Status render(std::int64_t frame, const DepthNoiseParameters& noise,
                std::vector<BodyPrimitive>& primitives, RenderWorkspace& workspace,
                DepthFrame& depth) const;

  SynthSpec spec_;
  BodyModel body_;
  MotionTimeline timeline_;
  StageGeometry stage_;
  std::int64_t frameCount_ = 0;
  std::vector<Solid> occluderSolids_;
};

// A few render workspaces reused between reads, so concurrent reads never share buffers.
class RenderWorkspacePool {
 public:
  // render(workspace) with a workspace no other call uses meanwhile.
  template <typename Render>
  auto withWorkspace(Render&& render) -> decltype(render(std::declval<RenderWorkspace&>())) {
    std::unique_ptr<RenderWorkspace> workspace = borrow();
    auto result = render(*workspace);
    giveBack(std::move(workspace));
    return result;
  }

 private:
  std::unique_ptr<RenderWorkspace> borrow();
  void giveBack(std::unique_ptr<RenderWorkspace> workspace);

  std::mutex mutex_;
  std::vector<std::unique_ptr<RenderWorkspace>> spare_;
};

// Depth frames of a SynthScene, rendered when read; nothing is held but a few workspaces.
class SyntheticDepthSource final : public DepthSource {
 public:
  explicit SyntheticDepthSource(std::shared_ptr<const SynthScene> scene);
  ~SyntheticDepthSource() override;
  std::int64_t frameCount() const override { return scene_->frameCount(); }
  Intrinsics intrinsics() const override { return scene_->spec().camera.intrinsics; }
  Result<DepthFrame> read(std::int64_t frame) const override;
  std::string describe() const override;

 private:
  std::shared_ptr<const SynthScene> scene_;
  mutable RenderWorkspacePool workspaces_;
};

// Colour frames of a SynthScene (SynthSpec::colour), rendered when read.
class SyntheticColourSource final : public ColourSource {
 public:
  explicit SyntheticColourSource(std::shared_ptr<const SynthScene> scene);
  std::int64_t frameCount() const override { return scene_->frameCount(); }
  int width() const override { return scene_->spec().camera.intrinsics.width; }
  int height() const override { return scene_->spec().camera.intrinsics.height; }
  Result<ColourFrame> read(std::int64_t frame) const override;
  std::string describe() const override;

 private:
  std::shared_ptr<const SynthScene> scene_;
  mutable RenderWorkspacePool workspaces_;
};

struct SyntheticCapture {
  Capture capture;
  std::shared_ptr<const SynthScene> scene;
  std::vector<SensorErrorRun> sensorErrorRuns;  // what went wrong in the sensor track, where
};

// Builds the tracks (all frames, in memory) and attaches the lazily rendered depth stream.
Result<SyntheticCapture> makeSyntheticCapture(const SynthSpec& spec,
                                              const ProgressReporter& progress = {});

// The truth track of a scene alone (role truth, name "truth").
SkeletonTrack makeTruthTrack(const SynthScene& scene);

}  // namespace segue
