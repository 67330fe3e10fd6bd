#include "segue/analysis/PoseFeatures.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace segue {

const char* toString(FeatureFrame frame) {
  switch (frame) {
    case FeatureFrame::RootRelative:
      return "root";
    case FeatureFrame::Camera:
      return "camera";
  }
  return "root";
}

Status FeatureSpec::validate(const JointSet& jointSet) const {
  const Location where{.field = "joint set " + jointSet.name()};
  if (joints.empty()) {
    return Status(StatusCode::InvalidArgument, "no feature joints given", where);
  }
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const Anatomy landmark = joints[k];
    if (landmark == Anatomy::Other) {
      return Status(StatusCode::InvalidArgument,
                    "feature " + std::to_string(k) + " is not an anatomical landmark", where);
    }
    if (std::find(joints.begin(), joints.begin() + static_cast<std::ptrdiff_t>(k), landmark) !=
        joints.begin() + static_cast<std::ptrdiff_t>(k)) {
      return Status(StatusCode::InvalidArgument,
                    std::string("feature joint ") + toString(landmark) + " is listed twice", where);
    }
    if (!jointSet.indexOf(landmark)) {
      return Status(StatusCode::InvalidArgument,
                    std::string("joint set has no ") + toString(landmark) +
                        " landmark, which the feature list needs",
                    where);
    }
  }
  if (frame == FeatureFrame::RootRelative && !jointSet.indexOf(Anatomy::Pelvis) &&
      !(jointSet.indexOf(Anatomy::HipLeft) && jointSet.indexOf(Anatomy::HipRight))) {
    return Status(StatusCode::InvalidArgument,
                  "root-relative features need the hip centre: a Pelvis landmark or both hips; "
                  "the joint set has neither (use the camera frame)",
                  where);
  }
  return Status::ok();
}

std::string FeatureSpec::describe() const {
  std::string text;
  for (const Anatomy landmark : joints) {
    if (!text.empty()) text += ",";
    text += toString(landmark);
  }
  text += frame == FeatureFrame::RootRelative ? " relative to the hip centre" : " in camera frame";
  return text;
}

std::vector<std::string> FeatureSpec::landmarkNames() const {
  std::vector<std::string> names;
  for (const Anatomy landmark : joints)
    names.emplace_back(toString(landmark));
  return names;
}

Result<FeatureSpec> FeatureSpec::fromNames(const std::vector<std::string>& landmarks,
                                           const std::string& frame) {
  FeatureSpec spec;
  if (!landmarks.empty()) {
    spec.joints.clear();
    for (const std::string& name : landmarks) {
      const auto landmark = anatomyFromString(name);
      if (!landmark || *landmark == Anatomy::Other) {
        return Status(StatusCode::InvalidArgument, "unknown feature landmark '" + name + "'");
      }
      if (std::find(spec.joints.begin(), spec.joints.end(), *landmark) != spec.joints.end()) {
        return Status(StatusCode::InvalidArgument,
                      "feature landmark '" + name + "' is listed twice");
      }
      spec.joints.push_back(*landmark);
    }
  }
  if (frame == "camera") {
    spec.frame = FeatureFrame::Camera;
  } else if (frame != "root" && !frame.empty()) {
    return Status(StatusCode::InvalidArgument,
                  "the feature frame must be root or camera, got '" + frame + "'");
  }
  return spec;
}

Result<PoseFeatures> PoseFeatures::fromCoordinates(std::string name, const FeatureSpec& spec,
                                                   std::int64_t frames,
                                                   std::vector<float> coordinates,
                                                   std::vector<std::uint8_t> valid) {
  const auto count = static_cast<std::size_t>(std::max<std::int64_t>(frames, 0));
  if (frames <= 0 || spec.joints.empty() || valid.size() != count ||
      coordinates.size() != count * spec.joints.size() * 3) {
    return Status(StatusCode::InvalidArgument,
                  "stored features of '" + name + "' do not match " + std::to_string(frames) +
                      " frames of " + std::to_string(spec.joints.size()) + " feature points");
  }
  PoseFeatures features;
  features.name_ = std::move(name);
  features.frames_ = frames;
  features.features_ = static_cast<int>(spec.joints.size());
  features.spec_ = spec;
  features.data_ = std::move(coordinates);
  features.valid_ = std::move(valid);
  for (std::size_t f = 0; f < count; ++f) {
    features.valid_[f] = features.valid_[f] != 0 ? 1 : 0;
    features.validCount_ += features.valid_[f];
    if (features.valid_[f] != 0) continue;
    for (std::size_t c = 0; c < static_cast<std::size_t>(features.features_) * 3; ++c)
      features.data_[c * count + f] = std::numeric_limits<float>::quiet_NaN();
  }
  return features;
}

Result<PoseFeatures> PoseFeatures::extract(const SkeletonTrack& track, const FeatureSpec& spec) {
  SEGUE_RETURN_IF_ERROR(spec.validate(track.jointSet()));
  const Location where{.field = "track " + track.name()};
  if (track.empty()) return Status(StatusCode::InvalidArgument, "the track has no frames", where);

  std::vector<int> jointIndex;
  for (const Anatomy landmark : spec.joints)
    jointIndex.push_back(*track.jointSet().indexOf(landmark));
  // The hip centre: the Pelvis joint, or halfway between the hips (NiTE has no pelvis joint).
  std::vector<int> rootJoints;
  if (spec.frame == FeatureFrame::RootRelative) {
    if (const auto pelvis = track.jointSet().indexOf(Anatomy::Pelvis)) {
      rootJoints = {*pelvis};
    } else {
      rootJoints = {*track.jointSet().indexOf(Anatomy::HipLeft),
                    *track.jointSet().indexOf(Anatomy::HipRight)};
    }
  }

  PoseFeatures features;
  features.name_ = track.name();
  features.frames_ = track.frameCount();
  features.features_ = static_cast<int>(spec.joints.size());
  features.spec_ = spec;
  const auto frames = static_cast<std::size_t>(features.frames_);
  features.data_.assign(frames * static_cast<std::size_t>(features.features_) * 3,
                        std::numeric_limits<float>::quiet_NaN());
  features.valid_.assign(frames, 0);

  auto usable = [&track](std::int64_t frame, int joint) {
    return track.states(frame)[static_cast<std::size_t>(joint)] != TrackingState::NotTracked &&
           track.position(frame, joint).allFinite();
  };
  for (std::int64_t f = 0; f < features.frames_; ++f) {
    bool valid = true;
    for (const int joint : rootJoints)
      valid = valid && usable(f, joint);
    for (const int joint : jointIndex)
      valid = valid && usable(f, joint);
    if (!valid) continue;
    Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    for (const int joint : rootJoints)
      origin += track.position(f, joint);
    if (!rootJoints.empty()) origin /= static_cast<float>(rootJoints.size());
    for (int k = 0; k < features.features_; ++k) {
      const Eigen::Vector3f point =
          track.position(f, jointIndex[static_cast<std::size_t>(k)]) - origin;
      for (int axis = 0; axis < 3; ++axis) {
        features.data_[(static_cast<std::size_t>(k) * 3 + static_cast<std::size_t>(axis)) * frames +
                       static_cast<std::size_t>(f)] = point[axis];
      }
    }
    features.valid_[static_cast<std::size_t>(f)] = 1;
    ++features.validCount_;
  }
  if (features.validCount_ == 0) {
    return Status(StatusCode::InvalidArgument,
                  "no frame has every feature joint tracked (" + spec.describe() + ")", where);
  }
  return features;
}

float distPose(const PoseFeatures& a, std::int64_t i, const PoseFeatures& b, std::int64_t j) {
  double sum = 0.0;
  for (int k = 0; k < a.featureCount(); ++k) {
    double squared = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double d = static_cast<double>(a.coordinate(k, axis)[i]) -
                       static_cast<double>(b.coordinate(k, axis)[j]);
      squared += d * d;
    }
    sum += std::sqrt(squared);
  }
  return static_cast<float>(sum);
}

bool distMotionDefined(const PoseFeatures& a, std::int64_t p, const PoseFeatures& b, std::int64_t q,
                       int window) {
  if (window < 1) return false;
  if (p < window - 1 || p > a.frameCount() - window - 1) return false;
  if (q < window - 1 || q > b.frameCount() - window - 1) return false;
  for (int i = 1 - window; i <= window; ++i) {
    if (!a.frameValid(p + i) || !b.frameValid(q + i)) return false;
  }
  return true;
}

float distMotion(const PoseFeatures& a, std::int64_t p, const PoseFeatures& b, std::int64_t q,
                 int window) {
  if (!distMotionDefined(a, p, b, q, window)) return std::numeric_limits<float>::quiet_NaN();
  double sum = 0.0;
  for (int i = 1 - window; i <= window; ++i)
    sum += distPose(a, p + i, b, q + i);
  return static_cast<float>(sum / (2.0 * window));
}

std::vector<std::uint8_t> definedWindowCentres(const PoseFeatures& features, int window) {
  const std::int64_t frames = features.frameCount();
  std::vector<std::uint8_t> defined(static_cast<std::size_t>(frames), 0);
  if (window < 1) return defined;
  // Sliding count of invalid frames over p + 1 - N .. p + N.
  std::int64_t invalidInWindow = 0;
  for (std::int64_t f = 0; f < std::min<std::int64_t>(2 * window, frames); ++f) {
    invalidInWindow += features.frameValid(f) ? 0 : 1;
  }
  for (std::int64_t p = window - 1; p <= frames - window - 1; ++p) {
    if (p > window - 1) {
      invalidInWindow += features.frameValid(p + window) ? 0 : 1;
      invalidInWindow -= features.frameValid(p - window) ? 0 : 1;
    }
    defined[static_cast<std::size_t>(p)] = invalidInWindow == 0 ? 1 : 0;
  }
  return defined;
}

Status validateDistMotionInputs(const PoseFeatures& a, const PoseFeatures& b, int window) {
  if (window < 1) {
    return Status(StatusCode::InvalidArgument,
                  "window N must be at least 1, got " + std::to_string(window));
  }
  if (!(a.spec() == b.spec())) {
    return Status(StatusCode::InvalidArgument, "feature specs differ: clip '" + a.name() +
                                                   "' uses " + a.spec().describe() + ", clip '" +
                                                   b.name() + "' uses " + b.spec().describe());
  }
  for (const PoseFeatures* clip : {&a, &b}) {
    if (clip->frameCount() < 2 * static_cast<std::int64_t>(window)) {
      return Status(StatusCode::InvalidArgument,
                    "clip '" + clip->name() + "' has " + std::to_string(clip->frameCount()) +
                        " frames; DistMotion with window N = " + std::to_string(window) +
                        " needs at least 2N = " + std::to_string(2 * window));
    }
  }
  return Status::ok();
}

}  // namespace segue
