#include "segue/synth/SyntheticCapture.h"

#include <cmath>

namespace segue {

Status SynthSpec::validate() const {
  if (!motionFromName(motion)) {
    std::string names;
    for (const MotionInfo& info : motionCatalogue()) {
      names += names.empty() ? "" : ", ";
      names += info.name;
    }
    return Status(StatusCode::InvalidArgument,
                  "unknown motion '" + motion + "'; expected one of: " + names,
                  Location{.field = "motion"});
  }
  if (!(durationSeconds > 0.0 && durationSeconds <= 3600.0)) {
    return Status(StatusCode::InvalidArgument, "duration must be in (0, 3600] s",
                  Location{.field = "duration"});
  }
  SEGUE_RETURN_IF_ERROR(camera.validate());
  if (frameCount() < 2) {
    return Status(StatusCode::InvalidArgument, "a capture needs at least 2 frames",
                  Location{.field = "duration"});
  }
  SEGUE_RETURN_IF_ERROR(body.validate());
  SEGUE_RETURN_IF_ERROR(variation.validate());
  SEGUE_RETURN_IF_ERROR(stage.validate());
  SEGUE_RETURN_IF_ERROR(depthNoise.validate());
  SEGUE_RETURN_IF_ERROR(sensorErrors.validate());
  for (std::size_t i = 0; i < occluders.size(); ++i) {
    Status valid = occluders[i].validate();
    if (!valid) {
      const std::string where = "occluders[" + std::to_string(i) + "]";
      const std::string& field = valid.where().field;
      return Status(valid.code(), valid.message(),
                    Location{.field = field.empty() ? where : where + "." + field});
    }
  }
  if (occluders.size() > 16) {
    return Status(StatusCode::InvalidArgument, "at most 16 occluders",
                  Location{.field = "occluders"});
  }
  return Status::ok();
}

std::int64_t SynthSpec::frameCount() const {
  return static_cast<std::int64_t>(std::llround(durationSeconds * camera.fps));
}

SynthScene::SynthScene(SynthSpec spec, BodyModel body, MotionTimeline timeline, std::int64_t frames)
    : spec_(std::move(spec)),
      body_(std::move(body)),
      timeline_(std::move(timeline)),
      stage_(StageGeometry::from(spec_.camera, spec_.stage)),
      frameCount_(frames) {
  for (const Occluder& occluder : spec_.occluders)
    occluderSolids_.push_back(stage_.solidOf(occluder));
}

bool SynthScene::hiddenByOccluder(const Eigen::Vector3d& point) const {
  if (point.z() <= 0.0) return false;
  const Eigen::Vector3d direction = point / point.z();  // z = 1: t is the depth
  RayHit hit;
  for (const Solid& solid : occluderSolids_) {
    if (intersectSolid(Eigen::Vector3d::Zero(), direction, solid, 0.0, hit) && hit.t < point.z())
      return true;
  }
  return false;
}

Result<std::shared_ptr<const SynthScene>> SynthScene::create(const SynthSpec& spec) {
  SEGUE_RETURN_IF_ERROR(spec.validate());
  auto body = BodyModel::create(spec.body);
  if (!body) return body.status();
  const MotionKind kind = *motionFromName(spec.motion);
  MotionTimeline timeline =
      MotionTimeline::build(kind, spec.durationSeconds, spec.variation, spec.seed);
  return std::shared_ptr<const SynthScene>(
      new SynthScene(spec, std::move(body).value(), std::move(timeline), spec.frameCount()));
}

void SynthScene::stagePose(std::int64_t frame, BodyPose& pose) const {
  const double seconds = static_cast<double>(frame) / spec_.camera.fps;
  poseBody(body_, timeline_.pose(body_, seconds), pose);
}

void SynthScene::truthJoints(std::int64_t frame, std::span<Eigen::Vector3d> out) const {
  BodyPose pose;
  stagePose(frame, pose);
  for (std::size_t j = 0; j < out.size() && j < pose.joints.size(); ++j) {
    out[j] = stage_.toCamera(pose.joints[j]);
  }
}

void SynthScene::bodyPrimitivesAt(std::int64_t frame, std::vector<BodyPrimitive>& out) const {
  std::array<Eigen::Vector3d, SynthJoint::Count> joints;
  truthJoints(frame, joints);
  bodyPrimitives(body_, std::span<const Eigen::Vector3d>(joints), out);
}

Status SynthScene::render(std::int64_t frame, const DepthNoiseParameters& noise,
                          std::vector<BodyPrimitive>& primitives, RenderWorkspace& workspace,
                          DepthFrame& depth) const {
  if (frame < 0 || frame >= frameCount_) {
    return Status(
        StatusCode::InvalidArgument,
        "frame " + std::to_string(frame) + " is outside 0.." + std::to_string(frameCount_ - 1),
        Location{.frame = frame});
  }
  bodyPrimitivesAt(frame, primitives);
  const auto planeList = planes();
  const RenderScene scene{primitives, planeList, occluderSolids_};
  renderDepth(spec_.camera.intrinsics, scene, noise, spec_.seed, frame, workspace, depth);
  return Status::ok();
}

Result<DepthFrame> SynthScene::renderFrame(std::int64_t frame, RenderWorkspace& workspace) const {
  std::vector<BodyPrimitive> primitives;
  DepthFrame depth(spec_.camera.intrinsics);
  SEGUE_RETURN_IF_ERROR(render(frame, spec_.depthNoise, primitives, workspace, depth));
  return depth;
}

namespace {

// Skin, shirt, trousers and shoes, by body part.
std::array<float, 3> clothingColour(BodyPart part) {
  switch (part) {
    case BodyPart::Head:
    case BodyPart::Neck:
    case BodyPart::HandLeft:
    case BodyPart::HandRight:
      return {224.0F, 172.0F, 138.0F};
    case BodyPart::Chest:
    case BodyPart::Abdomen:
    case BodyPart::Shoulders:
    case BodyPart::UpperArmLeft:
    case BodyPart::ForearmLeft:
    case BodyPart::UpperArmRight:
    case BodyPart::ForearmRight:
      return {58.0F, 112.0F, 176.0F};
    case BodyPart::FootLeft:
    case BodyPart::FootRight:
      return {35.0F, 32.0F, 30.0F};
    default:  // pelvis, thighs, shanks
      return {62.0F, 60.0F, 72.0F};
  }
}

}  // namespace

Result<ColourFrame> SynthScene::renderColour(std::int64_t frame, RenderWorkspace& workspace) const {
  // Only the exact hits matter here: the sensor's noise is not simulated (it leaves the hits
  // as they are).
  DepthNoiseParameters exact = spec_.depthNoise;
  exact.enabled = false;
  std::vector<BodyPrimitive> primitives;
  DepthFrame depth(spec_.camera.intrinsics);
  SEGUE_RETURN_IF_ERROR(render(frame, exact, primitives, workspace, depth));
  const int bodyLabels = static_cast<int>(primitives.size());
  const Intrinsics& k = spec_.camera.intrinsics;
  ColourFrame colour(k.width, k.height);
  const auto surfaces = workspace.surfaces();
  const auto incidence = workspace.incidenceCosine();
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const int label = surfaces[i];
    if (label == RenderWorkspace::kNoSurface) continue;  // nothing in range: black
    std::array<float, 3> base;
    if (label < bodyLabels) {
      base = clothingColour(primitives[static_cast<std::size_t>(label)].part);
    } else if (label == bodyLabels) {
      base = {150.0F, 138.0F, 118.0F};  // floor
    } else if (label == bodyLabels + 1) {
      base = {206.0F, 204.0F, 196.0F};  // wall
    } else {
      base = {128.0F, 84.0F, 52.0F};  // an occluder: brown wood
    }
    // Lit from the camera: a surface facing it is brightest.
    const float shade = 0.3F + 0.7F * std::abs(incidence[i]);
    for (int c = 0; c < 3; ++c) {
      colour.rgb()[i * 3 + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(
          std::lround(std::min(255.0F, base[static_cast<std::size_t>(c)] * shade)));
    }
  }
  return colour;
}

Result<DepthFrame> SynthScene::renderFrame(std::int64_t frame) const {
  RenderWorkspace workspace;
  return renderFrame(frame, workspace);
}

std::unique_ptr<RenderWorkspace> RenderWorkspacePool::borrow() {
  {
    std::lock_guard lock(mutex_);
    if (!spare_.empty()) {
      std::unique_ptr<RenderWorkspace> workspace = std::move(spare_.back());
      spare_.pop_back();
      return workspace;
    }
  }
  return std::make_unique<RenderWorkspace>();
}

void RenderWorkspacePool::giveBack(std::unique_ptr<RenderWorkspace> workspace) {
  std::lock_guard lock(mutex_);
  if (spare_.size() < 4) spare_.push_back(std::move(workspace));
}

SyntheticDepthSource::SyntheticDepthSource(std::shared_ptr<const SynthScene> scene)
    : scene_(std::move(scene)) {}
SyntheticDepthSource::~SyntheticDepthSource() = default;

Result<DepthFrame> SyntheticDepthSource::read(std::int64_t frame) const {
  auto depth = workspaces_.withWorkspace(
      [&](RenderWorkspace& workspace) { return scene_->renderFrame(frame, workspace); });
  if (!depth) return Status(depth.status()).within(Location{.file = describe()});
  return depth;
}

std::string SyntheticDepthSource::describe() const {
  return "synthetic depth of '" + scene_->spec().captureName() + "' (seed " +
         std::to_string(scene_->spec().seed) + ")";
}

SyntheticColourSource::SyntheticColourSource(std::shared_ptr<const SynthScene> scene)
    : scene_(std::move(scene)) {}

Result<ColourFrame> SyntheticColourSource::read(std::int64_t frame) const {
  auto colour = workspaces_.withWorkspace(
      [&](RenderWorkspace& workspace) { return scene_->renderColour(frame, workspace); });
  if (!colour) return Status(colour.status()).within(Location{.file = describe()});
  return colour;
}

std::string SyntheticColourSource::describe() const {
  return "synthetic colour of '" + scene_->spec().captureName() + "' (seed " +
         std::to_string(scene_->spec().seed) + ")";
}

SkeletonTrack makeTruthTrack(const SynthScene& scene) {
  const std::int64_t frames = scene.frameCount();
  SkeletonTrack track = SkeletonTrack::zeros(
      "truth", TrackRole::GroundTruth, sharedJointSet(JointSet::kinectV1()), frames, scene.fps());
#pragma omp parallel for schedule(static)
  for (std::int64_t f = 0; f < frames; ++f) {
    std::array<Eigen::Vector3d, SynthJoint::Count> joints;
    scene.truthJoints(f, joints);
    auto positions = track.positions(f);
    auto states = track.states(f);
    auto confidences = track.confidences(f);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      positions[j] = joints[j].cast<float>();
      states[j] = TrackingState::Tracked;
      confidences[j] = 1.0F;
    }
  }
  return track;
}

Result<SyntheticCapture> makeSyntheticCapture(const SynthSpec& spec,
                                              const ProgressReporter& progress) {
  auto created = SynthScene::create(spec);
  if (!created) return created.status();
  std::shared_ptr<const SynthScene> scene = std::move(created).value();
  progress.report(0.0, "posing " + spec.captureName());
  SkeletonTrack truth = makeTruthTrack(*scene);
  if (progress.cancelled()) return Status(StatusCode::Cancelled, "cancelled");
  progress.report(0.5, "sensor skeleton of " + spec.captureName());
  SensorSkeleton sensor =
      makeSensorSkeleton(truth, scene->body(), spec.sensorErrors, spec.seed, "sensor");

  SyntheticCapture result{Capture(spec.captureName(), spec.camera.fps), scene,
                          std::move(sensor.runs)};
  result.capture.addTrack(std::move(truth));
  result.capture.addTrack(std::move(sensor.track));
  // A repetition's marker is the first frame at or after its start.
  for (double start : scene->timeline().repetitionStarts(spec.durationSeconds)) {
    const auto frame = static_cast<std::int64_t>(std::ceil(start * spec.camera.fps - 1e-9));
    if (frame < scene->frameCount()) result.capture.markers().push_back({frame, "repetition"});
  }
  result.capture.setDepthSource(std::make_shared<SyntheticDepthSource>(scene));
  if (spec.colour) {
    // Rendered through the depth camera itself: registered pixel for pixel.
    result.capture.setColourSource(std::make_shared<SyntheticColourSource>(scene), true);
  }
  progress.report(1.0, "built " + spec.captureName());
  return result;
}

}  // namespace segue
