#include "segue/fitting/CapsuleBody.h"

#include <algorithm>
#include <cmath>

#include "segue/capture/SkeletonTrack.h"
#include "segue/synth/BodyModel.h"

namespace segue {
namespace {

using J = SynthJoint;
constexpr double kReferenceHeight = 1.75;

// Body frame (x to the person's left, y up, z forward) -> the camera's optical frame for a
// person facing the camera: the person's left is the camera's +x, up is -y, forward is -z.
Eigen::Vector3f toOptical(const Eigen::Vector3d& body) {
  return {static_cast<float>(body.x()), static_cast<float>(-body.y()),
          static_cast<float>(-body.z())};
}

// The bones from the ankle to the head (legs averaged): the part of the height they span.
double verticalBoneSum(const Rig& rig) {
  const double leg = 0.5 * (rig.boneLength(J::KneeLeft) + rig.boneLength(J::AnkleLeft) +
                            rig.boneLength(J::KneeRight) + rig.boneLength(J::AnkleRight));
  return leg + rig.boneLength(J::Spine) + rig.boneLength(J::ShoulderCenter) +
         rig.boneLength(J::Head);
}

// Height / verticalBoneSum for the anthropometric body: the rest (ankle to floor, hip centre
// to hip joint, head top) scales with the bones.
double heightPerBoneSum() {
  static const double ratio = [] {
    const BodyModel body = BodyModel::create({.heightMetres = kReferenceHeight}).value();
    std::vector<Eigen::Vector3f> offsets(static_cast<std::size_t>(J::Count));
    for (int j = 0; j < J::Count; ++j)
      offsets[static_cast<std::size_t>(j)] = toOptical(body.restOffset(j));
    const Rig rig = Rig::create(sharedJointSet(JointSet::kinectV1()), offsets).value();
    return kReferenceHeight / verticalBoneSum(rig);
  }();
  return ratio;
}

}  // namespace

AxisProjection projectOntoAxis(const Eigen::Vector3f& point, const Eigen::Vector3f& a,
                               const Eigen::Vector3f& b) {
  const Eigen::Vector3f ab = b - a;
  const float length2 = ab.squaredNorm();
  AxisProjection out;
  out.s = length2 > 1e-12F ? std::clamp((point - a).dot(ab) / length2, 0.0F, 1.0F) : 0.0F;
  out.nearest = a + out.s * ab;
  out.axisDistance = (point - out.nearest).norm();
  return out;
}

CapsuleBody::CapsuleBody(Rig rig, double height, double girth)
    : rig_(std::move(rig)), height_(height), girth_(girth) {
  buildCapsules();
}

Result<CapsuleBody> CapsuleBody::fromHeight(double heightMetres, double girth) {
  auto body = BodyModel::create({.heightMetres = heightMetres, .girth = girth});
  if (!body) return body.status();
  std::vector<Eigen::Vector3f> offsets(static_cast<std::size_t>(J::Count));
  for (int j = 0; j < J::Count; ++j)
    offsets[static_cast<std::size_t>(j)] = toOptical(body->restOffset(j));
  auto rig = Rig::create(sharedJointSet(JointSet::kinectV1()), std::move(offsets));
  if (!rig) return rig.status();
  return CapsuleBody(std::move(rig).value(), heightMetres, girth);
}

Result<CapsuleBody> CapsuleBody::fromRig(Rig rig, double girth) {
  if (!(rig.jointSet() == JointSet::kinectV1())) {
    return Status(StatusCode::Unsupported,
                  "the articulated body is laid out for the kinect_v1 joint set; this rig has '" +
                      rig.jointSet().name() + "'");
  }
  const double height = verticalBoneSum(rig) * heightPerBoneSum();
  if (!(height >= 1.0 && height <= 2.3)) {
    return Status(StatusCode::InvalidArgument,
                  "the skeleton's bones imply a standing height of " + std::to_string(height) +
                      " m, outside 1.0-2.3 m: not a person's proportions");
  }
  if (!(girth >= 0.6 && girth <= 1.8)) {
    return Status(StatusCode::InvalidArgument, "girth must lie in 0.6-1.8");
  }
  return CapsuleBody(std::move(rig), height, girth);
}

CapsuleBody CapsuleBody::withGirth(double girth) const {
  return CapsuleBody(rig_, height_, girth);
}

void CapsuleBody::buildCapsules() {
  // Radii of the synthetic person's flesh at this height and girth (segue/synth/BodyModel.cpp);
  // the torso's ellipsoids become three upright capsules as deep as the torso, side by side
  // so that together they are as wide.
  const double s = height_ / kReferenceHeight;
  const double g = girth_;
  const auto r = [](double metres) { return static_cast<float>(metres); };
  const float neck = r(0.055 * s * g), shoulders = r(0.055 * s * g);
  const float upperArm = r(0.047 * s * g), forearm = r(0.037 * s * g);
  const float hand = r(0.028 * s * std::sqrt(g)), thigh = r(0.070 * s * g);
  const float shank = r(0.050 * s * g), foot = r(0.030 * s);
  const float head = r(0.090 * s), chestDepth = r(0.105 * s * g);
  const float abdomenDepth = r(0.095 * s * g), pelvisDepth = r(0.105 * s * g);

  auto joint = [](int j) { return CapsuleEnd{j, j, 0.0F}; };
  auto blend = [](int a, int b, float t) { return CapsuleEnd{a, b, t}; };
  capsules_.clear();
  auto add = [&](std::string name, CapsuleEnd a, CapsuleEnd b, float radius) {
    capsules_.push_back({std::move(name), a, b, radius});
  };
  add("head", blend(J::ShoulderCenter, J::Head, 0.9F), blend(J::ShoulderCenter, J::Head, 1.2F),
      head);
  add("neck", joint(J::ShoulderCenter), blend(J::ShoulderCenter, J::Head, 0.5F), neck);
  add("shoulders", joint(J::ShoulderLeft), joint(J::ShoulderRight), shoulders);
  add("chest", blend(J::Spine, J::ShoulderCenter, 0.35F), blend(J::Spine, J::ShoulderCenter, 0.8F),
      chestDepth);
  add("chest left", blend(J::ShoulderCenter, J::ShoulderLeft, 0.3F),
      blend(J::Spine, J::HipLeft, 0.6F), chestDepth);
  add("chest right", blend(J::ShoulderCenter, J::ShoulderRight, 0.3F),
      blend(J::Spine, J::HipRight, 0.6F), chestDepth);
  add("abdomen", joint(J::HipCenter), joint(J::Spine), abdomenDepth);
  add("pelvis", joint(J::HipLeft), joint(J::HipRight), pelvisDepth);
  for (int side = 0; side < 2; ++side) {
    const std::string which = side == 0 ? " left" : " right";
    const int shoulder = side == 0 ? J::ShoulderLeft : J::ShoulderRight;
    add("upper arm" + which, joint(shoulder), joint(shoulder + 1), upperArm);
    add("forearm" + which, joint(shoulder + 1), joint(shoulder + 2), forearm);
    // The fingers reach about as far beyond the hand joint as the wrist is behind it.
    add("hand" + which, joint(shoulder + 2), blend(shoulder + 2, shoulder + 3, 1.9F), hand);
    const int hip = side == 0 ? J::HipLeft : J::HipRight;
    add("thigh" + which, joint(hip), joint(hip + 1), thigh);
    add("shank" + which, joint(hip + 1), joint(hip + 2), shank);
    add("foot" + which, blend(hip + 2, hip + 3, 0.2F), blend(hip + 2, hip + 3, 1.6F), foot);
  }
}

LocalPose CapsuleBody::standingPose(const Eigen::Vector3f& root) const {
  LocalPose pose = LocalPose::identity(rig_.jointCount());
  pose.rootTranslation = root;
  return pose;
}

}  // namespace segue
