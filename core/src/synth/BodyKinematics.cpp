#include "segue/synth/BodyKinematics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace segue {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d rotX(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix();
}
Matrix3d rotY(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix();
}
Matrix3d rotZ(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix();
}

// Share of the spine's bend taken by the lower (hip centre -> spine) segment.
constexpr double kLowerSpineShare = 0.4;

// Arm rotation relative to the chest; `side` is +1 for the left arm and -1 for the right, which
// mirrors the sideways angles.
Matrix3d upperArmRotation(const ArmAngles& arm, double side) {
  return rotZ(side * arm.abduction) * rotX(-arm.flexion) * rotY(side * arm.twist);
}

// Two-bone leg: places the knee in the plane of hip, ankle and the knee's pointing direction,
// then builds thigh and shank frames whose x axis is that plane's normal, so the knee is a pure
// hinge and bone lengths are exact.
bool solveLeg(const Vector3d& hip, const Vector3d& ankle, const Vector3d& kneeDirection,
              double thigh, double shank, Vector3d& knee, Matrix3d& thighFrame,
              Matrix3d& shankFrame, Vector3d& reachedAnkle) {
  Vector3d toAnkle = ankle - hip;
  double distance = toAnkle.norm();
  const double reach = (thigh + shank) * (1.0 - 1e-9);
  const bool reached = distance <= reach;
  const Vector3d along = toAnkle / distance;
  distance = std::clamp(distance, std::abs(thigh - shank) + 1e-6, reach);
  reachedAnkle = hip + along * distance;
  Vector3d bend = kneeDirection - kneeDirection.dot(along) * along;
  if (bend.norm() < 1e-9) bend = along.unitOrthogonal();
  bend.normalize();
  const double a = (thigh * thigh - shank * shank + distance * distance) / (2.0 * distance);
  const double h = std::sqrt(std::max(0.0, thigh * thigh - a * a));
  knee = hip + a * along + h * bend;

  const Vector3d x = kneeDirection.cross(along).normalized();
  auto boneFrame = [&x](const Vector3d& from, const Vector3d& to) {
    Matrix3d frame;
    frame.col(0) = x;
    frame.col(1) = (from - to).normalized();  // local -y runs down the bone
    frame.col(2) = x.cross(frame.col(1));
    return frame;
  };
  thighFrame = boneFrame(hip, knee);
  shankFrame = boneFrame(knee, reachedAnkle);
  return reached;
}

}  // namespace

PoseAngles restPose(const BodyModel& body) {
  PoseAngles pose;
  const double deg = M_PI / 180.0;
  pose.left.abduction = pose.right.abduction = 8.0 * deg;
  pose.left.elbow = pose.right.elbow = 8.0 * deg;
  pose.stanceHalfWidth = body.defaultStanceHalfWidth();
  pose.toeOut = 8.0 * deg;
  return pose;
}

double standingDropForStance(const BodyModel& body, double stanceHalfWidth) {
  using J = SynthJoint;
  const double hipHeight = body.hipCenterHeight() + body.restOffset(J::HipLeft).y();
  const double hipLateral = body.restOffset(J::HipLeft).x();
  const double vertical = hipHeight - body.ankleHeight();
  const double defaultLateral = body.defaultStanceHalfWidth() - hipLateral;
  const double reach2 = vertical * vertical + defaultLateral * defaultLateral;
  const double lateral = stanceHalfWidth - hipLateral;
  return vertical - std::sqrt(std::max(0.0, reach2 - lateral * lateral));
}

void poseBody(const BodyModel& body, const PoseAngles& angles, BodyPose& pose) {
  using J = SynthJoint;
  auto& p = pose.joints;
  auto& w = pose.frames;
  auto place = [&](int joint, int parent, const Matrix3d& frame) {
    w[static_cast<std::size_t>(joint)] = frame;
    p[static_cast<std::size_t>(joint)] =
        p[static_cast<std::size_t>(parent)] + frame * body.restOffset(joint);
  };

  // Root: pelvis orientation and position.
  w[J::HipCenter] = rotY(angles.yaw) * rotX(angles.lean) * rotZ(-angles.roll);
  p[J::HipCenter] = Vector3d(0.0, body.hipCenterHeight(), 0.0) + angles.rootOffset;

  // Spine, upper spine, neck: the bend is shared so the back curves.
  const double lower = kLowerSpineShare;
  const double upper = 1.0 - kLowerSpineShare;
  place(J::Spine, J::HipCenter,
        w[J::HipCenter] * rotX(lower * angles.spineFlexion) * rotZ(-lower * angles.spineLateral) *
            rotY(lower * angles.spineTwist));
  place(J::ShoulderCenter, J::Spine,
        w[J::Spine] * rotX(upper * angles.spineFlexion) * rotZ(-upper * angles.spineLateral) *
            rotY(upper * angles.spineTwist));
  const Matrix3d& chest = w[J::ShoulderCenter];
  place(J::Head, J::ShoulderCenter, chest * rotX(angles.neckFlexion) * rotY(angles.neckTurn));

  // Arms hang from the chest; the clavicle lifts the shoulder joint.
  for (int side = 0; side < 2; ++side) {
    const double mirror = side == 0 ? 1.0 : -1.0;
    const ArmAngles& arm = side == 0 ? angles.left : angles.right;
    const int shoulder = side == 0 ? J::ShoulderLeft : J::ShoulderRight;
    place(shoulder, J::ShoulderCenter, chest * rotZ(mirror * arm.clavicle));
    const Matrix3d upperArm = chest * upperArmRotation(arm, mirror);
    place(shoulder + 1, shoulder, upperArm);
    const Matrix3d forearm = upperArm * rotX(-arm.elbow);
    place(shoulder + 2, shoulder + 1, forearm);
    place(shoulder + 3, shoulder + 2, forearm * rotX(-arm.wrist));
  }

  // Legs: hips ride on the pelvis, feet stay planted, knees point where the pelvis faces.
  pose.legsReached = true;
  const Vector3d kneeDirection = w[J::HipCenter].col(2);
  for (int side = 0; side < 2; ++side) {
    const double mirror = side == 0 ? 1.0 : -1.0;
    const int hip = side == 0 ? J::HipLeft : J::HipRight;
    place(hip, J::HipCenter, w[J::HipCenter]);
    Vector3d plantedAnkle(mirror * angles.stanceHalfWidth, body.ankleHeight(),
                          angles.stanceForward);
    // Only a turned stance is rotated, so every other pose keeps its exact bits.
    if (angles.stanceTurn != 0.0) plantedAnkle = rotY(angles.stanceTurn) * plantedAnkle;
    Vector3d knee;
    Vector3d ankle;
    Matrix3d thighFrame;
    Matrix3d shankFrame;
    const bool reached = solveLeg(p[static_cast<std::size_t>(hip)], plantedAnkle, kneeDirection,
                                  body.boneLength(hip + 1), body.boneLength(hip + 2), knee,
                                  thighFrame, shankFrame, ankle);
    pose.legsReached = pose.legsReached && reached;
    w[static_cast<std::size_t>(hip + 1)] = thighFrame;
    p[static_cast<std::size_t>(hip + 1)] = knee;
    w[static_cast<std::size_t>(hip + 2)] = shankFrame;
    p[static_cast<std::size_t>(hip + 2)] = ankle;
    place(hip + 3, hip + 2,
          angles.stanceTurn != 0.0 ? Matrix3d(rotY(angles.stanceTurn + mirror * angles.toeOut))
                                   : rotY(mirror * angles.toeOut));
  }
}

}  // namespace segue
