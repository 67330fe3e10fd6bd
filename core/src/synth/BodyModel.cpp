#include "segue/synth/BodyModel.h"
#include "segue/util/NumberText.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace segue {
namespace {

using Eigen::Vector3d;

// Segment ratios of the standing height H (Winter, "Biomechanics and Motor Control of Human
// Movement", fig. 4.1, after Drillis & Contini 1966), placed where the Kinect v1 puts its
// joints: the hip centre above the hip joints, the spine joint low in the back, the shoulder
// centre at the base of the neck, the head joint at the centre of the head.
constexpr double kHipJointHeight = 0.530;  // greater trochanter
constexpr double kHipCenterAboveHips = 0.045;
constexpr double kHipHalfSpacing = 0.050;
constexpr double kSpineAboveHipCenter = 0.040;
constexpr double kShoulderCenterAboveSpine = 0.200;  // shoulder centre at ~0.815 H
constexpr double kNeckLength = 0.115;                // to the head centre at ~0.93 H
constexpr double kHeadForward = 0.015;
constexpr double kShoulderHalfSpacing = 0.100;  // joint centres, inside the 0.259 H breadth
constexpr double kShoulderDrop = 0.035;
constexpr double kUpperArm = 0.186;
constexpr double kForearm = 0.146;
constexpr double kWristToHand = 0.050;  // Kinect's hand joint: the middle of the palm
constexpr double kThigh = 0.245;
constexpr double kShank = 0.246;
constexpr double kAnkleHeight = 0.039;
constexpr double kFootForward = 0.030;  // Kinect's foot joint: ahead of and below the ankle
constexpr double kStanceHalfWidth = 0.055;
// Knees are soft when standing; also leaves the leg solver room for small sway.
constexpr double kStandingKneeDrop = 0.003;

// Flesh of an average adult of 1.75 m, scaled by H / 1.75 and girth.
constexpr double kReferenceHeight = 1.75;

Vector3d unitOr(const Vector3d& v, const Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Vector3d(v / n) : fallback;
}

// Right-handed frame with `up` exact and `lateral` made orthogonal to it; columns are
// (lateral, up, forward).
Eigen::Matrix3d frameFrom(const Vector3d& lateral, const Vector3d& up) {
  const Vector3d y = unitOr(up, Vector3d::UnitY());
  Vector3d x = lateral - lateral.dot(y) * y;
  x = unitOr(x, y.unitOrthogonal());
  Eigen::Matrix3d frame;
  frame.col(0) = x;
  frame.col(1) = y;
  frame.col(2) = x.cross(y);
  return frame;
}

}  // namespace

const char* toString(BodyPart part) {
  static constexpr const char* kNames[] = {
      "head",          "neck",           "chest",        "abdomen",    "pelvis",
      "shoulders",     "upper_arm_left", "forearm_left", "hand_left",  "upper_arm_right",
      "forearm_right", "hand_right",     "thigh_left",   "shank_left", "foot_left",
      "thigh_right",   "shank_right",    "foot_right"};
  const auto i = static_cast<std::size_t>(part);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

bool isTorso(BodyPart part) {
  return part == BodyPart::Chest || part == BodyPart::Abdomen || part == BodyPart::Pelvis;
}

Status BodyParameters::validate() const {
  if (!(heightMetres >= 1.0 && heightMetres <= 2.3)) {
    return Status(StatusCode::InvalidArgument,
                  "body height " + shortestText(heightMetres) + " m is outside 1.0..2.3 m");
  }
  if (!(girth >= 0.6 && girth <= 1.8)) {
    return Status(StatusCode::InvalidArgument,
                  "body girth " + std::to_string(girth) + " is outside 0.6..1.8");
  }
  return Status::ok();
}

BodyPrimitive BodyPrimitive::capsule(BodyPart part, const Vector3d& a, const Vector3d& b,
                                     double radius) {
  BodyPrimitive p;
  p.shape = Shape::Capsule;
  p.part = part;
  p.a = a;
  p.b = b;
  p.radius = radius;
  p.centre = 0.5 * (a + b);
  return p;
}

BodyPrimitive BodyPrimitive::ellipsoid(BodyPart part, const Vector3d& centre,
                                       const Eigen::Matrix3d& axes, const Vector3d& radii) {
  BodyPrimitive p;
  p.shape = Shape::Ellipsoid;
  p.part = part;
  p.centre = centre;
  p.axes = axes;
  p.radii = radii;
  return p;
}

double BodyPrimitive::signedDistance(const Vector3d& point) const {
  if (shape == Shape::Capsule) {
    const Vector3d ab = b - a;
    const double length2 = ab.squaredNorm();
    const double s = length2 > 0.0 ? std::clamp((point - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    return (point - (a + s * ab)).norm() - radius;
  }
  const Vector3d offset = point - centre;
  const Vector3d scaled = (axes.transpose() * offset).cwiseQuotient(radii);
  const double k = scaled.norm();
  if (k < 1e-12) return -radii.minCoeff();
  return offset.norm() * (1.0 - 1.0 / k);
}

void BodyPrimitive::bounds(Vector3d& low, Vector3d& high) const {
  if (shape == Shape::Capsule) {
    low = a.cwiseMin(b).array() - radius;
    high = a.cwiseMax(b).array() + radius;
    return;
  }
  // Half-extent along world axis i of a rotated ellipsoid: sqrt(sum_j (axes_ij r_j)^2).
  const Vector3d extent = (axes * radii.asDiagonal()).rowwise().norm();
  low = centre - extent;
  high = centre + extent;
}

Result<BodyModel> BodyModel::create(const BodyParameters& parameters) {
  SEGUE_RETURN_IF_ERROR(parameters.validate());
  BodyModel m;
  m.parameters_ = parameters;
  const double h = parameters.heightMetres;
  const double s = h / kReferenceHeight;
  const double g = parameters.girth;
  using J = SynthJoint;

  m.footRadius_ = 0.030 * s;
  m.ankleHeight_ = kAnkleHeight * h;
  m.stanceHalfWidth_ = kStanceHalfWidth * h;
  m.hipCenterHeight_ = (kHipJointHeight + kHipCenterAboveHips - kStandingKneeDrop) * h;

  auto& o = m.offsets_;
  o[J::HipCenter] = Vector3d::Zero();
  o[J::Spine] = {0.0, kSpineAboveHipCenter * h, 0.0};
  o[J::ShoulderCenter] = {0.0, kShoulderCenterAboveSpine * h, 0.0};
  o[J::Head] = {0.0, kNeckLength * h, kHeadForward * h};
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1.0 : -1.0;  // left is +x in the body frame
    const int shoulder = side == 0 ? J::ShoulderLeft : J::ShoulderRight;
    o[shoulder] = {x * kShoulderHalfSpacing * h, -kShoulderDrop * h, 0.0};
    o[shoulder + 1] = {0.0, -kUpperArm * h, 0.0};
    o[shoulder + 2] = {0.0, -kForearm * h, 0.0};
    o[shoulder + 3] = {0.0, -kWristToHand * h, 0.0};
    const int hip = side == 0 ? J::HipLeft : J::HipRight;
    o[hip] = {x * kHipHalfSpacing * h, -kHipCenterAboveHips * h, 0.0};
    o[hip + 1] = {0.0, -kThigh * h, 0.0};
    o[hip + 2] = {0.0, -kShank * h, 0.0};
    o[hip + 3] = {0.0, -(m.ankleHeight_ - m.footRadius_), kFootForward * h};
  }

  Flesh& f = m.flesh_;
  f.neck = 0.055 * s * g;
  f.shoulders = 0.055 * s * g;
  f.upperArm = 0.047 * s * g;
  f.forearm = 0.037 * s * g;
  f.hand = 0.028 * s * std::sqrt(g);
  f.thigh = 0.070 * s * g;
  f.shank = 0.050 * s * g;
  f.foot = m.footRadius_;
  f.head = Vector3d(0.078, 0.115, 0.095) * s;
  f.chest = Vector3d(0.155 * g, 0.150, 0.105 * g) * s;
  f.abdomen = Vector3d(0.140 * g, 0.110, 0.095 * g) * s;
  f.pelvis = Vector3d(0.165 * g, 0.100, 0.105 * g) * s;

  auto& d = m.fleshDepth_;
  d[J::HipCenter] = f.pelvis.z();
  d[J::Spine] = f.abdomen.z();
  d[J::ShoulderCenter] = f.neck;
  d[J::Head] = f.head.z();
  for (int shoulder : {static_cast<int>(J::ShoulderLeft), static_cast<int>(J::ShoulderRight)}) {
    d[shoulder] = f.shoulders;
    d[shoulder + 1] = f.upperArm;
    d[shoulder + 2] = f.forearm;
    d[shoulder + 3] = f.hand;
  }
  for (int hip : {static_cast<int>(J::HipLeft), static_cast<int>(J::HipRight)}) {
    d[hip] = f.thigh;
    d[hip + 1] = f.shank;
    d[hip + 2] = f.shank;
    d[hip + 3] = f.foot;
  }
  return m;
}

double BodyModel::boneLength(int joint) const {
  return restOffset(joint).norm();
}

namespace {

template <typename Scalar>
void buildPrimitives(const BodyModel& body, std::span<const Eigen::Matrix<Scalar, 3, 1>> joints,
                     std::vector<BodyPrimitive>& out) {
  assert(joints.size() == static_cast<std::size_t>(SynthJoint::Count));
  using J = SynthJoint;
  auto at = [&](int j) -> Vector3d {
    return joints[static_cast<std::size_t>(j)].template cast<double>();
  };
  const BodyModel::Flesh& f = body.flesh();
  const double s = body.parameters().heightMetres / kReferenceHeight;
  out.resize(static_cast<std::size_t>(kBodyPrimitiveCount));
  auto put = [&](const BodyPrimitive& p) { out[static_cast<std::size_t>(p.part)] = p; };

  const Vector3d shoulderLateral = at(J::ShoulderLeft) - at(J::ShoulderRight);
  const Vector3d hipLateral = at(J::HipLeft) - at(J::HipRight);

  // Head: centred on the head joint, upright along the neck, a little ahead of it.
  const Eigen::Matrix3d headFrame = frameFrom(shoulderLateral, at(J::Head) - at(J::ShoulderCenter));
  put(BodyPrimitive::ellipsoid(BodyPart::Head, at(J::Head) + headFrame.col(2) * (0.01 * s),
                               headFrame, f.head));
  put(BodyPrimitive::capsule(BodyPart::Neck, at(J::ShoulderCenter), at(J::Head), f.neck));

  // Chest hangs from the shoulder line; abdomen around the spine joint; pelvis between the hip
  // centre and the hip joints.
  const Vector3d upperUp = at(J::ShoulderCenter) - at(J::Spine);
  const Eigen::Matrix3d chestFrame = frameFrom(shoulderLateral, upperUp);
  put(BodyPrimitive::ellipsoid(BodyPart::Chest, at(J::ShoulderCenter) - 0.42 * upperUp, chestFrame,
                               f.chest));
  const Eigen::Matrix3d abdomenFrame =
      frameFrom(shoulderLateral.normalized() + hipLateral.normalized(), upperUp);
  put(BodyPrimitive::ellipsoid(BodyPart::Abdomen, at(J::Spine) + 0.1 * upperUp, abdomenFrame,
                               f.abdomen));
  const Eigen::Matrix3d pelvisFrame = frameFrom(hipLateral, at(J::Spine) - at(J::HipCenter));
  const Vector3d hipMid = 0.5 * (at(J::HipLeft) + at(J::HipRight));
  put(BodyPrimitive::ellipsoid(BodyPart::Pelvis, 0.5 * (at(J::HipCenter) + hipMid), pelvisFrame,
                               f.pelvis));
  put(BodyPrimitive::capsule(BodyPart::Shoulders, at(J::ShoulderLeft), at(J::ShoulderRight),
                             f.shoulders));

  for (int side = 0; side < 2; ++side) {
    const int shoulder = side == 0 ? J::ShoulderLeft : J::ShoulderRight;
    const auto part = [side](BodyPart left, BodyPart right) { return side == 0 ? left : right; };
    put(BodyPrimitive::capsule(part(BodyPart::UpperArmLeft, BodyPart::UpperArmRight), at(shoulder),
                               at(shoulder + 1), f.upperArm));
    put(BodyPrimitive::capsule(part(BodyPart::ForearmLeft, BodyPart::ForearmRight),
                               at(shoulder + 1), at(shoulder + 2), f.forearm));
    // The fingers reach about as far beyond the hand joint as the wrist is behind it.
    const Vector3d wrist = at(shoulder + 2);
    const Vector3d hand = at(shoulder + 3);
    put(BodyPrimitive::capsule(part(BodyPart::HandLeft, BodyPart::HandRight), wrist,
                               hand + 0.9 * (hand - wrist), f.hand));

    const int hip = side == 0 ? J::HipLeft : J::HipRight;
    put(BodyPrimitive::capsule(part(BodyPart::ThighLeft, BodyPart::ThighRight), at(hip),
                               at(hip + 1), f.thigh));
    put(BodyPrimitive::capsule(part(BodyPart::ShankLeft, BodyPart::ShankRight), at(hip + 1),
                               at(hip + 2), f.shank));
    // Foot: from heel to toes along the sole, through the foot joint. The sole direction is
    // the ankle-to-foot bone turned up by its rest slope about the hips' lateral axis, which
    // keeps a planted foot flat however the shank leans.
    const Vector3d ankle = at(hip + 2);
    const Vector3d foot = at(hip + 3);
    const Vector3d& rest = body.restOffset(hip + 3);
    const double slope = std::atan2(-rest.y(), rest.z());
    const Vector3d lateral = unitOr(hipLateral, Vector3d::UnitX());
    const Vector3d forward =
        unitOr(Eigen::AngleAxisd(-slope, lateral) * (foot - ankle), lateral.unitOrthogonal());
    put(BodyPrimitive::capsule(part(BodyPart::FootLeft, BodyPart::FootRight),
                               foot - forward * (0.10 * s), foot + forward * (0.09 * s), f.foot));
  }
}

}  // namespace

void bodyPrimitives(const BodyModel& body, std::span<const Eigen::Vector3f> joints,
                    std::vector<BodyPrimitive>& out) {
  buildPrimitives<float>(body, joints, out);
}

void bodyPrimitives(const BodyModel& body, std::span<const Eigen::Vector3d> joints,
                    std::vector<BodyPrimitive>& out) {
  buildPrimitives<double>(body, joints, out);
}

}  // namespace segue
