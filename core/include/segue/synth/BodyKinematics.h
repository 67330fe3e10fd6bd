#pragma once
// Forward kinematics of the synthetic body: joint angles plus a small root motion give joint
// positions with exact bone lengths. Legs are solved so that the feet stay planted on the floor.
//
// Frame of this file (the stage frame): origin on the floor under the person's rest position,
// x to the person's left, y up, z forward (toward the camera when the person faces it).

#include <Eigen/Core>
#include <array>

#include "segue/synth/BodyModel.h"

namespace segue {

// Angles in radians. Positive abduction lifts the arm sideways, positive flexion forward,
// positive twist rotates the upper arm outward; positive elbow and wrist flexion bend forward
// from the hanging arm; clavicle elevation lifts the shoulder joint.
struct ArmAngles {
  double abduction = 0.0;
  double flexion = 0.0;
  double twist = 0.0;
  double elbow = 0.0;
  double wrist = 0.0;
  double clavicle = 0.0;
};

struct PoseAngles {
  // Root (hip centre) displacement from standing, stage frame, metres. Keep y <= 0: a planted
  // leg cannot reach a hip raised above its standing height.
  Eigen::Vector3d rootOffset = Eigen::Vector3d::Zero();
  double yaw = 0.0;           // turns the pelvis to the person's left
  double lean = 0.0;          // tips the pelvis forward
  double roll = 0.0;          // tips the pelvis toward the person's right
  double spineFlexion = 0.0;  // forward bend, spread over the lower and upper spine
  double spineLateral = 0.0;  // bend to the person's left
  double spineTwist = 0.0;    // upper body turns to the person's left
  double neckFlexion = 0.0;   // chin down
  double neckTurn = 0.0;      // face turns to the person's left
  ArmAngles left;
  ArmAngles right;
  // Feet: planted at (+-stanceHalfWidth, ankle height, stanceForward), toes turned out.
  double stanceHalfWidth = 0.0;
  double stanceForward = 0.0;
  double toeOut = 0.0;
  // The stance turned about the vertical through the stance centre, to the person's left: feet
  // that have stepped round with a body turning to the side.
  double stanceTurn = 0.0;
};

// A posed body in the stage frame: joint positions and, per joint, the orientation of the bone
// that ends at it (identity in the rest pose; the root's is the pelvis orientation).
struct BodyPose {
  std::array<Eigen::Vector3d, SynthJoint::Count> joints{};
  std::array<Eigen::Matrix3d, SynthJoint::Count> frames{};
  bool legsReached = true;  // false when a hip was too far from its planted foot
};

// The pose a person stands in: arms hanging slightly away from the body, feet a little apart.
PoseAngles restPose(const BodyModel& body);

// How far the hips must sink from standing height for feet planted `stanceHalfWidth` from the
// middle to keep the knees as soft as in the default stance (wide stances need it).
double standingDropForStance(const BodyModel& body, double stanceHalfWidth);

void poseBody(const BodyModel& body, const PoseAngles& angles, BodyPose& pose);

}  // namespace segue
