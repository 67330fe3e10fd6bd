#include "segue/animation/Animator.h"
#include "segue/util/NumberText.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

namespace segue {
namespace {

// u with (1 + u) e^-u = 1/2: a critically damped spring started at rest halves its offset
// after one half-life when its rate is u / halfLife.
constexpr double kHalfLifeRate = 1.6783469900166608;
// Inertialization offsets are dropped after this many half-lives (below 1e-15 of the start).
constexpr double kInertializationSpan = 30.0;

Status commandError(const std::string& message, double time) {
  return Status(StatusCode::InvalidArgument,
                message + " (command at t = " + std::to_string(time) + " s)");
}

Eigen::Quaternionf alignedTo(const Eigen::Quaternionf& q, const Eigen::Quaternionf& reference) {
  if (q.dot(reference) >= 0.0F) return q;
  Eigen::Quaternionf flipped;
  flipped.coeffs() = -q.coeffs();
  return flipped;
}

// J_l^-1(phi) = I - [phi]/2 + (1/theta^2 - (1 + cos theta) / (2 theta sin theta)) [phi]^2.
Eigen::Matrix3f inverseLeftJacobian(const Eigen::Vector3f& phi) {
  Eigen::Matrix3f cross;
  cross << 0.0F, -phi.z(), phi.y(), phi.z(), 0.0F, -phi.x(), -phi.y(), phi.x(), 0.0F;
  const double theta = phi.norm();
  // Series near zero: 1/12 + theta^2/720.
  const double factor = theta < 1e-3 ? 1.0 / 12.0 + theta * theta / 720.0
                                     : 1.0 / (theta * theta) - (1.0 + std::cos(theta)) /
                                                                   (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3f::Identity() - 0.5F * cross + static_cast<float>(factor) * cross * cross;
}

template <typename T>
T catmullRom(const T& p0, const T& p1, const T& p2, const T& p3, float f) {
  const float f2 = f * f;
  const float f3 = f2 * f;
  return 0.5F * ((2.0F * p1) + (p2 - p0) * f + (2.0F * p0 - 5.0F * p1 + 4.0F * p2 - p3) * f2 +
                 (3.0F * p1 - p0 - 3.0F * p2 + p3) * f3);
}

}  // namespace

const char* toString(PoseSpace space) {
  return space == PoseSpace::Positions ? "positions" : "local-rotations";
}

Eigen::Vector3f rotationVector(const Eigen::Quaternionf& q) {
  const Eigen::Quaternionf p =
      q.w() < 0.0F ? Eigen::Quaternionf(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  const float sine = p.vec().norm();
  if (sine < 1e-7F) return 2.0F * p.vec();
  const float angle = 2.0F * std::atan2(sine, p.w());
  return p.vec() * (angle / sine);
}

Eigen::Quaternionf fromRotationVector(const Eigen::Vector3f& v) {
  const float angle = v.norm();
  if (angle < 1e-7F)
    return Eigen::Quaternionf(1.0F, 0.5F * v.x(), 0.5F * v.y(), 0.5F * v.z()).normalized();
  return Eigen::Quaternionf(Eigen::AngleAxisf(angle, v / angle));
}

Eigen::Vector3f decayOffset(const Eigen::Vector3f& x0, const Eigen::Vector3f& v0, double halfLife,
                            double elapsed) {
  const double rate = kHalfLifeRate / halfLife;
  const auto decay = static_cast<float>(std::exp(-rate * elapsed));
  const Eigen::Vector3f j = v0 + static_cast<float>(rate) * x0;
  return (x0 + j * static_cast<float>(elapsed)) * decay;
}

Status AnimatorOptions::validate() const {
  if (maxLayers < 2) return Status(StatusCode::InvalidArgument, "maxLayers must be at least 2");
  if (!(velocityStep > 0.0) || !std::isfinite(velocityStep)) {
    return Status(StatusCode::InvalidArgument, "velocityStep must be positive");
  }
  return Status::ok();
}

Animator::Animator(std::shared_ptr<const ClipLibrary> library, AnimatorOptions options)
    : library_(std::move(library)), options_(options) {
  assert(library_ && "an animator needs a clip library");
  assert(options_.validate().isOk());
}

Result<Animator> Animator::create(std::shared_ptr<const ClipLibrary> library,
                                  AnimatorOptions options) {
  if (!library) return Status(StatusCode::InvalidArgument, "an animator needs a clip library");
  SEGUE_RETURN_IF_ERROR(options.validate());
  return Animator(std::move(library), options);
}

float Animator::Instance::weightAt(double time) const {
  if (time < startTime || time >= stopTime || time >= silentFrom) return 0.0F;
  std::size_t k = keys.size();
  while (k > 0 && keys[k - 1].time > time)
    --k;
  if (k == 0) return 0.0F;
  const WeightKey& a = keys[k - 1];
  if (k == keys.size()) return a.weight;
  const WeightKey& b = keys[k];
  const auto alpha = static_cast<float>((time - a.time) / (b.time - a.time));
  return a.weight + (b.weight - a.weight) * alpha;
}

double Animator::Instance::clipTime(double time, const Clip& source) const {
  const double local = startClipTime + std::max(0.0, (time - startTime) * speed);
  if (wrap == WrapMode::Loop) return std::fmod(local, source.length());
  return std::min(local, source.length());
}

void Animator::Instance::refresh() {
  silentFrom = stopTime;
  if (keys.back().weight == 0.0F) silentFrom = std::min(silentFrom, keys.back().time);
}

Status Animator::checkCommand(double time, int clip, const PlayOptions& options) const {
  if (!std::isfinite(time)) return commandError("command time is not finite", time);
  if (time < lastCommandTime_) {
    return commandError("commands must come in time order; the previous one was at t = " +
                            std::to_string(lastCommandTime_) + " s",
                        time);
  }
  if (clip < 0 || clip >= library_->size()) {
    return commandError(
        "no clip " + std::to_string(clip) + " in a library of " + std::to_string(library_->size()),
        time);
  }
  if (!(options.speed > 0.0) || !std::isfinite(options.speed)) {
    return commandError("playback speed must be positive and finite", time);
  }
  const double length = library_->clip(clip).length();
  if (!(options.clipTime >= 0.0 && options.clipTime <= length)) {
    return commandError("start clip time " + shortestText(options.clipTime) +
                            " s is outside the clip's 0.." + std::to_string(length) + " s",
                        time);
  }
  return Status::ok();
}

Status Animator::checkFade(double fadeLength) const {
  if (!(fadeLength >= 0.0) || !std::isfinite(fadeLength)) {
    return Status(StatusCode::InvalidArgument,
                  "fade length must be finite and not negative, got " + std::to_string(fadeLength));
  }
  return Status::ok();
}

int Animator::targetInstance(double time, int clip, const PlayOptions& options) {
  if (options.start == ClipStart::Continue) {
    for (int i = instanceCount() - 1; i >= 0; --i) {
      const Instance& instance = instances_[static_cast<std::size_t>(i)];
      if (instance.clip == clip && time >= instance.startTime && time < instance.silentFrom) {
        return i;
      }
    }
  }
  const Clip& source = library_->clip(clip);
  Instance instance;
  instance.clip = clip;
  instance.startTime = time;
  instance.startClipTime = options.clipTime;
  instance.speed = options.speed;
  instance.wrap = options.wrap.value_or(source.wrapMode());
  if (instance.wrap == WrapMode::Once) {
    instance.stopTime = time + (source.length() - options.clipTime) / options.speed;
  }
  instance.keys.push_back({time, 0.0F});
  instance.refresh();
  instances_.push_back(std::move(instance));
  return instanceCount() - 1;
}

void Animator::setFade(Instance& instance, double time, float target, double fadeLength) const {
  if (time >= instance.stopTime) return;
  const float now = instance.weightAt(time);
  while (!instance.keys.empty() && instance.keys.back().time > time)
    instance.keys.pop_back();
  instance.keys.push_back({time, now});
  instance.keys.push_back({time + fadeLength, target});
  instance.refresh();
}

void Animator::enforceLayerLimit(double time, int keep) {
  for (;;) {
    int alive = 0;
    int lightest = -1;
    float lightestWeight = 2.0F;
    for (int i = 0; i < instanceCount(); ++i) {
      const Instance& instance = instances_[static_cast<std::size_t>(i)];
      if (time < instance.startTime || time >= instance.silentFrom) continue;
      ++alive;
      const float weight = instance.weightAt(time);
      if (i != keep && weight < lightestWeight) {
        lightestWeight = weight;
        lightest = i;
      }
    }
    if (alive <= options_.maxLayers || lightest < 0) return;
    Instance& dropped = instances_[static_cast<std::size_t>(lightest)];
    dropped.stopTime = time;
    dropped.refresh();
  }
}

void Animator::endCorrections(double time) {
  for (Correction& correction : corrections_)
    correction.endTime = std::min(correction.endTime, time);
}

void Animator::stopOthers(double time, int keep) {
  for (int i = 0; i < instanceCount(); ++i) {
    Instance& instance = instances_[static_cast<std::size_t>(i)];
    if (i == keep || time >= instance.stopTime) continue;
    instance.stopTime = std::max(time, instance.startTime);
    instance.refresh();
  }
}

Status Animator::play(double time, int clip, const PlayOptions& options) {
  SEGUE_RETURN_IF_ERROR(checkCommand(time, clip, options));
  const int target = targetInstance(time, clip, options);
  stopOthers(time, target);
  setFade(instances_[static_cast<std::size_t>(target)], time, 1.0F, 0.0);
  lastCommandTime_ = time;
  return Status::ok();
}

Status Animator::crossFade(double time, int clip, double fadeLength, const PlayOptions& options) {
  SEGUE_RETURN_IF_ERROR(checkCommand(time, clip, options));
  SEGUE_RETURN_IF_ERROR(checkFade(fadeLength));
  const int target = targetInstance(time, clip, options);
  for (int i = 0; i < instanceCount(); ++i) {
    Instance& instance = instances_[static_cast<std::size_t>(i)];
    if (i == target || time < instance.startTime || time >= instance.silentFrom) continue;
    setFade(instance, time, 0.0F, fadeLength);
  }
  setFade(instances_[static_cast<std::size_t>(target)], time, 1.0F, fadeLength);
  enforceLayerLimit(time, target);
  lastCommandTime_ = time;
  return Status::ok();
}

Status Animator::blend(double time, int clip, double targetWeight, double fadeLength,
                       const PlayOptions& options) {
  SEGUE_RETURN_IF_ERROR(checkCommand(time, clip, options));
  SEGUE_RETURN_IF_ERROR(checkFade(fadeLength));
  if (!(targetWeight >= 0.0 && targetWeight <= 1.0)) {
    return commandError("blend weight must be in [0, 1], got " + std::to_string(targetWeight),
                        time);
  }
  const int target = targetInstance(time, clip, options);
  setFade(instances_[static_cast<std::size_t>(target)], time, static_cast<float>(targetWeight),
          fadeLength);
  enforceLayerLimit(time, target);
  lastCommandTime_ = time;
  return Status::ok();
}

Status Animator::fadeOut(double time, int clip, double fadeLength) {
  SEGUE_RETURN_IF_ERROR(checkCommand(time, clip, PlayOptions{}));
  SEGUE_RETURN_IF_ERROR(checkFade(fadeLength));
  for (Instance& instance : instances_) {
    if (instance.clip != clip || time < instance.startTime || time >= instance.silentFrom) continue;
    setFade(instance, time, 0.0F, fadeLength);
  }
  lastCommandTime_ = time;
  return Status::ok();
}

Status Animator::fadeInstance(double time, int instance, double targetWeight, double fadeLength) {
  if (instance < 0 || instance >= instanceCount()) {
    return commandError("no instance " + std::to_string(instance), time);
  }
  SEGUE_RETURN_IF_ERROR(
      checkCommand(time, instances_[static_cast<std::size_t>(instance)].clip, PlayOptions{}));
  SEGUE_RETURN_IF_ERROR(checkFade(fadeLength));
  if (!(targetWeight >= 0.0 && targetWeight <= 1.0)) {
    return commandError("weight must be in [0, 1], got " + std::to_string(targetWeight), time);
  }
  setFade(instances_[static_cast<std::size_t>(instance)], time, static_cast<float>(targetWeight),
          fadeLength);
  lastCommandTime_ = time;
  return Status::ok();
}

Status Animator::inertialize(double time, int clip, double halfLife, const PlayOptions& options) {
  SEGUE_RETURN_IF_ERROR(checkCommand(time, clip, options));
  if (!(halfLife > 0.0) || !std::isfinite(halfLife)) {
    return commandError(
        "inertialization half-life must be positive, got " + std::to_string(halfLife), time);
  }
  if (options_.poseSpace != PoseSpace::LocalRotations) {
    return commandError("inertialization works on local rotations; the animator blends positions",
                        time);
  }
  // The pose the viewer sees now and a step ago, before the switch.
  const double h = options_.velocityStep;
  AnimatorScratch scratch = makeScratch();
  LocalPose before;
  LocalPose earlier;
  sample(time, before, scratch);
  sample(time - h, earlier, scratch);

  const int target = targetInstance(time, clip, options);
  LocalPose now;
  LocalPose next;
  sampleInstance(target, time, now);
  sampleInstance(target, time + h, next);

  Correction correction;
  correction.kind = CorrectionKind::Inertialization;
  correction.startTime = time;
  correction.endTime = time + kInertializationSpan * halfLife;
  correction.targetInstance = target;
  correction.parameter = halfLife;
  const int n = rig().jointCount();
  correction.offset.resize(static_cast<std::size_t>(n) + 1);
  correction.velocity.resize(static_cast<std::size_t>(n) + 1);
  const auto inverseStep = static_cast<float>(1.0 / h);
  for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
    const Eigen::Quaternionf& s = before.localRotations[j];
    const Eigen::Quaternionf& t = now.localRotations[j];
    correction.offset[j] = rotationVector(s * t.conjugate());
    const Eigen::Vector3f sourceVelocity =
        rotationVector(s * earlier.localRotations[j].conjugate()) * inverseStep;
    const Eigen::Vector3f targetVelocity =
        rotationVector(next.localRotations[j] * t.conjugate()) * inverseStep;
    // out = exp(x) t turns the target's angular velocity by the offset: compensate so that
    // the output leaves the switch with the source's angular velocity.
    // The offset's rotation vector moves at J^-1 times its angular velocity (J: the left
    // Jacobian of SO(3)); for offsets of a radian or more the difference matters.
    const Eigen::Quaternionf offset = s * t.conjugate();
    correction.velocity[j] =
        inverseLeftJacobian(correction.offset[j]) * (sourceVelocity - offset * targetVelocity);
  }
  const auto root = static_cast<std::size_t>(n);
  correction.offset[root] = before.rootTranslation - now.rootTranslation;
  correction.velocity[root] = (before.rootTranslation - earlier.rootTranslation) * inverseStep -
                              (next.rootTranslation - now.rootTranslation) * inverseStep;

  endCorrections(time);  // their effect is in `before`, from which the new offset starts
  corrections_.push_back(std::move(correction));
  stopOthers(time, target);
  setFade(instances_[static_cast<std::size_t>(target)], time, 1.0F, 0.0);
  lastCommandTime_ = time;
  return Status::ok();
}

Status Animator::splineSwitch(double time, int clip, double knotSpacing,
                              const PlayOptions& options) {
  SEGUE_RETURN_IF_ERROR(checkCommand(time, clip, options));
  if (!(knotSpacing > 0.0) || !std::isfinite(knotSpacing)) {
    return commandError("spline knot spacing must be positive, got " + std::to_string(knotSpacing),
                        time);
  }
  if (options_.poseSpace != PoseSpace::LocalRotations) {
    return commandError("the spline switch works on local rotations; the animator blends positions",
                        time);
  }
  // Knots of the motion as it would have gone on (before the switch is recorded) ...
  AnimatorScratch scratch = makeScratch();
  Correction correction;
  correction.kind = CorrectionKind::Spline;
  correction.startTime = time;
  correction.endTime = time + 4.0 * knotSpacing;
  correction.parameter = knotSpacing;
  correction.knots.resize(7);
  for (int k = 0; k < 3; ++k) {
    sample(time + (k - 1) * knotSpacing, correction.knots[static_cast<std::size_t>(k)], scratch);
  }
  LocalPose sourceMiddle;
  sample(time + 2.0 * knotSpacing, sourceMiddle, scratch);

  // ... and of the new clip, which starts at the switch.
  const int target = targetInstance(time, clip, options);
  correction.targetInstance = target;
  for (int k = 3; k < 7; ++k) {
    sampleInstance(target, time + (k - 1) * knotSpacing,
                   correction.knots[static_cast<std::size_t>(k)]);
  }
  // The middle knot: halfway between where the old motion and the new clip are then.
  LocalPose& middle = correction.knots[3];
  sampleInstance(target, time + 2.0 * knotSpacing, middle);
  middle.rootTranslation = 0.5F * (middle.rootTranslation + sourceMiddle.rootTranslation);
  for (std::size_t j = 0; j < middle.localRotations.size(); ++j) {
    const Eigen::Quaternionf& a = sourceMiddle.localRotations[j];
    middle.localRotations[j] = a.slerp(0.5F, middle.localRotations[j]);
  }

  endCorrections(time);
  corrections_.push_back(std::move(correction));
  stopOthers(time, target);
  setFade(instances_[static_cast<std::size_t>(target)], time, 1.0F, 0.0);
  lastCommandTime_ = time;
  return Status::ok();
}

AnimatorScratch Animator::makeScratch() const {
  AnimatorScratch scratch;
  const int n = rig().jointCount();
  const auto capacity = static_cast<std::size_t>(options_.maxLayers) + 1;
  scratch.layers.assign(capacity, LocalPose::identity(n));
  scratch.weights.assign(capacity, 0.0F);
  scratch.instances.assign(capacity, -1);
  scratch.globals.assign(static_cast<std::size_t>(n), Eigen::Quaternionf::Identity());
  scratch.positions.assign(static_cast<std::size_t>(n), Eigen::Vector3f::Zero());
  scratch.target = LocalPose::identity(n);
  scratch.spline = LocalPose::identity(n);
  return scratch;
}

void Animator::sampleInstance(int instance, double time, LocalPose& out) const {
  const Instance& state = instances_[static_cast<std::size_t>(instance)];
  const Clip& clip = library_->clip(state.clip);
  clip.sampleClamped(state.clipTime(time, clip), out);
}

int Animator::gatherLayers(double time, AnimatorScratch& scratch) const {
  int count = 0;
  // The last slot of scratch.layers stays free for samplePositions.
  const int capacity = static_cast<int>(scratch.weights.size()) - 1;
  for (int i = 0; i < instanceCount() && count < capacity; ++i) {
    const float weight = instances_[static_cast<std::size_t>(i)].weightAt(time);
    if (!(weight > 0.0F)) continue;
    // Insertion by weight, heaviest first; the later instance first on a tie.
    int slot = count++;
    while (slot > 0 && scratch.weights[static_cast<std::size_t>(slot) - 1] <= weight) {
      scratch.weights[static_cast<std::size_t>(slot)] =
          scratch.weights[static_cast<std::size_t>(slot) - 1];
      scratch.instances[static_cast<std::size_t>(slot)] =
          scratch.instances[static_cast<std::size_t>(slot) - 1];
      --slot;
    }
    scratch.weights[static_cast<std::size_t>(slot)] = weight;
    scratch.instances[static_cast<std::size_t>(slot)] = i;
  }
  return count;
}

int Animator::holdInstance(double time) const {
  // Nothing holds weight: the pose stays where the last layer left it (as in Unity, where
  // transforms keep their last animated values).
  int best = -1;
  double bestTime = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < instanceCount(); ++i) {
    const Instance& instance = instances_[static_cast<std::size_t>(i)];
    if (instance.startTime <= time && instance.silentFrom <= time &&
        instance.silentFrom >= bestTime) {
      best = i;
      bestTime = instance.silentFrom;
    }
  }
  return best;
}

void Animator::sampleBase(double time, LocalPose& out, AnimatorScratch& scratch) const {
  const int n = rig().jointCount();
  out.resize(n);
  const int count = gatherLayers(time, scratch);
  if (count == 0) {
    const int hold = holdInstance(time);
    if (hold >= 0) {
      sampleInstance(hold, instances_[static_cast<std::size_t>(hold)].silentFrom, out);
    } else if (!instances_.empty()) {
      // Before anything plays the pose is the first clip's first frame, so that a switch at
      // the very start measures no velocity from a pose nobody saw.
      sampleInstance(0, instances_[0].startTime, out);
    } else {
      out = LocalPose::identity(n);
    }
    return;
  }
  if (count == 1) {
    sampleInstance(scratch.instances[0], time, out);
    return;
  }
  float total = 0.0F;
  for (int k = 0; k < count; ++k) {
    total += scratch.weights[static_cast<std::size_t>(k)];
    sampleInstance(scratch.instances[static_cast<std::size_t>(k)], time,
                   scratch.layers[static_cast<std::size_t>(k)]);
  }
  const LocalPose& first = scratch.layers[0];
  out.rootTranslation.setZero();
  for (int k = 0; k < count; ++k) {
    out.rootTranslation += (scratch.weights[static_cast<std::size_t>(k)] / total) *
                           scratch.layers[static_cast<std::size_t>(k)].rootTranslation;
  }
  for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
    const Eigen::Quaternionf& reference = first.localRotations[j];
    if (options_.rotationBlend == RotationBlend::Nlerp) {
      Eigen::Vector4f sum = Eigen::Vector4f::Zero();
      for (int k = 0; k < count; ++k) {
        const Eigen::Quaternionf& q = scratch.layers[static_cast<std::size_t>(k)].localRotations[j];
        const float w = scratch.weights[static_cast<std::size_t>(k)];
        sum += (q.dot(reference) >= 0.0F ? w : -w) * q.coeffs();
      }
      Eigen::Quaternionf q;
      q.coeffs() = sum.normalized();
      out.localRotations[j] = q;
    } else {
      Eigen::Quaternionf q = reference;
      float accumulated = scratch.weights[0];
      for (int k = 1; k < count; ++k) {
        const float w = scratch.weights[static_cast<std::size_t>(k)];
        accumulated += w;
        q = q.slerp(w / accumulated, scratch.layers[static_cast<std::size_t>(k)].localRotations[j]);
      }
      out.localRotations[j] = q.normalized();
    }
  }
}

void Animator::applyCorrections(double time, LocalPose& pose, AnimatorScratch& scratch) const {
  const auto n = static_cast<std::size_t>(rig().jointCount());
  for (const Correction& correction : corrections_) {
    if (time < correction.startTime || time >= correction.endTime) continue;
    const double elapsed = time - correction.startTime;
    if (correction.kind == CorrectionKind::Inertialization) {
      for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Vector3f offset = decayOffset(correction.offset[j], correction.velocity[j],
                                                   correction.parameter, elapsed);
        pose.localRotations[j] = (fromRotationVector(offset) * pose.localRotations[j]).normalized();
      }
      pose.rootTranslation +=
          decayOffset(correction.offset[n], correction.velocity[n], correction.parameter, elapsed);
      continue;
    }
    // Spline: segment s between knots s+1 and s+2 of the seven (one phantom knot each side).
    const double u = elapsed / correction.parameter;
    const int segment = std::clamp(static_cast<int>(std::floor(u)), 0, 3);
    const auto f = static_cast<float>(u - segment);
    const LocalPose* k = correction.knots.data() + segment;
    LocalPose& spline = scratch.spline;
    spline.resize(static_cast<int>(n));
    spline.rootTranslation = catmullRom(k[0].rootTranslation, k[1].rootTranslation,
                                        k[2].rootTranslation, k[3].rootTranslation, f);
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Quaternionf& q1 = k[1].localRotations[j];
      const Eigen::Vector4f c =
          catmullRom(alignedTo(k[0].localRotations[j], q1).coeffs(), q1.coeffs(),
                     alignedTo(k[2].localRotations[j], q1).coeffs(),
                     alignedTo(k[3].localRotations[j], q1).coeffs(), f);
      spline.localRotations[j].coeffs() = c.normalized();
    }
    // Applied as an offset from the new clip, so that later fades stay continuous.
    sampleInstance(correction.targetInstance, time, scratch.target);
    pose.rootTranslation += spline.rootTranslation - scratch.target.rootTranslation;
    for (std::size_t j = 0; j < n; ++j) {
      pose.localRotations[j] =
          (spline.localRotations[j] * scratch.target.localRotations[j].conjugate() *
           pose.localRotations[j])
              .normalized();
    }
  }
}

void Animator::sample(double time, LocalPose& out, AnimatorScratch& scratch) const {
  sampleBase(time, out, scratch);
  applyCorrections(time, out, scratch);
}

void Animator::samplePositions(double time, std::span<Eigen::Vector3f> out,
                               AnimatorScratch& scratch) const {
  const int n = rig().jointCount();
  assert(static_cast<int>(out.size()) == n);
  if (options_.poseSpace == PoseSpace::LocalRotations) {
    LocalPose& pose = scratch.layers.back();
    sample(time, pose, scratch);
    rig().toPositions(pose, out, scratch.globals);
    return;
  }
  const int count = gatherLayers(time, scratch);
  if (count <= 1) {
    LocalPose& pose = scratch.layers.back();
    sampleBase(time, pose, scratch);
    rig().toPositions(pose, out, scratch.globals);
    return;
  }
  float total = 0.0F;
  for (int k = 0; k < count; ++k)
    total += scratch.weights[static_cast<std::size_t>(k)];
  for (auto& p : out)
    p.setZero();
  for (int k = 0; k < count; ++k) {
    LocalPose& layer = scratch.layers[static_cast<std::size_t>(k)];
    sampleInstance(scratch.instances[static_cast<std::size_t>(k)], time, layer);
    rig().toPositions(layer, scratch.positions, scratch.globals);
    const float w = scratch.weights[static_cast<std::size_t>(k)] / total;
    for (int j = 0; j < n; ++j)
      out[static_cast<std::size_t>(j)] += w * scratch.positions[static_cast<std::size_t>(j)];
  }
}

int Animator::layers(double time, std::span<LayerState> out) const {
  // The heaviest out.size() layers, kept sorted in `out` itself so that the query allocates
  // nothing; the later instance first on a tie, as sampling orders them.
  const int capacity = static_cast<int>(out.size());
  int written = 0;
  float total = 0.0F;
  for (int i = 0; i < instanceCount(); ++i) {
    const Instance& instance = instances_[static_cast<std::size_t>(i)];
    const float weight = instance.weightAt(time);
    if (!(weight > 0.0F)) continue;
    total += weight;
    int slot = written < capacity ? written++ : capacity;
    while (slot > 0 && out[static_cast<std::size_t>(slot) - 1].weight <= weight) {
      if (slot < capacity)
        out[static_cast<std::size_t>(slot)] = out[static_cast<std::size_t>(slot) - 1];
      --slot;
    }
    if (slot >= capacity) continue;
    const Clip& clip = library_->clip(instance.clip);
    LayerState& layer = out[static_cast<std::size_t>(slot)];
    layer.instance = i;
    layer.clip = instance.clip;
    layer.clipTime = instance.clipTime(time, clip);
    layer.speed = instance.speed;
    layer.wrap = instance.wrap;
    layer.weight = weight;
    layer.targetWeight = instance.keys.back().weight;
  }
  for (int k = 0; k < written; ++k) {
    LayerState& layer = out[static_cast<std::size_t>(k)];
    layer.normalizedWeight = layer.weight / total;
  }
  return written;
}

std::optional<LayerState> Animator::dominantLayer(double time) const {
  LayerState layer;
  if (layers(time, std::span<LayerState>(&layer, 1)) == 0) return std::nullopt;
  return layer;
}

}  // namespace segue
