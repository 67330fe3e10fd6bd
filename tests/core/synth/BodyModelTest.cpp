// Anthropometry and kinematics of the synthetic body.

#include <gtest/gtest.h>

#include <cmath>

#include "segue/skeleton/JointSet.h"
#include "segue/synth/BodyKinematics.h"
#include "segue/synth/BodyModel.h"

namespace segue {
namespace {

using J = SynthJoint;
constexpr double kDeg = M_PI / 180.0;

BodyModel model(double height = 1.75, double girth = 1.0) {
  return BodyModel::create({height, girth}).value();
}

std::vector<BodyPrimitive> flesh(const BodyModel& body, const BodyPose& pose) {
  std::vector<BodyPrimitive> out;
  bodyPrimitives(body, std::span<const Eigen::Vector3d>(pose.joints), out);
  return out;
}

TEST(BodyModel, JointOrderIsKinectV1) {
  const JointSet& set = JointSet::kinectV1();
  ASSERT_EQ(set.size(), static_cast<int>(J::Count));
  EXPECT_EQ(set.joint(J::HandLeft).name, "HandLeft");
  EXPECT_EQ(set.joint(J::FootRight).name, "FootRight");
  EXPECT_EQ(set.parent(J::ElbowRight), J::ShoulderRight);
}

TEST(BodyModel, BoneLengthsFollowWintersRatios) {
  for (double height : {1.55, 1.75, 1.95}) {
    const BodyModel body = model(height);
    EXPECT_NEAR(body.boneLength(J::ElbowLeft), 0.186 * height, 1e-12);
    EXPECT_NEAR(body.boneLength(J::WristRight), 0.146 * height, 1e-12);
    EXPECT_NEAR(body.boneLength(J::KneeLeft), 0.245 * height, 1e-12);
    EXPECT_NEAR(body.boneLength(J::AnkleRight), 0.246 * height, 1e-12);
    EXPECT_NEAR(body.ankleHeight(), 0.039 * height, 1e-12);
    // Left and right mirror each other.
    EXPECT_NEAR(body.restOffset(J::ShoulderLeft).x(), -body.restOffset(J::ShoulderRight).x(),
                1e-12);
  }
}

TEST(BodyModel, StandingBodyIsAsTallAsItsHeightAndStandsOnTheFloor) {
  for (double height : {1.6, 1.75, 1.9}) {
    const BodyModel body = model(height);
    BodyPose pose;
    poseBody(body, restPose(body), pose);
    EXPECT_TRUE(pose.legsReached);
    double top = -1.0;
    double bottom = 10.0;
    for (const BodyPrimitive& p : flesh(body, pose)) {
      Eigen::Vector3d low;
      Eigen::Vector3d high;
      p.bounds(low, high);
      top = std::max(top, high.y());
      bottom = std::min(bottom, low.y());
    }
    EXPECT_NEAR(top, height, 0.02 * height);
    EXPECT_NEAR(bottom, 0.0, 1e-3);  // feet rest on the floor
    EXPECT_NEAR(pose.joints[J::AnkleLeft].y(), 0.039 * height, 1e-9);
    // Kinect's head joint is the middle of the head, not its top.
    EXPECT_NEAR(pose.joints[J::Head].y(), 0.93 * height, 0.01 * height);
  }
}

TEST(BodyModel, EveryJointLiesInsideTheFlesh) {
  const BodyModel body = model();
  BodyPose pose;
  poseBody(body, restPose(body), pose);
  const auto primitives = flesh(body, pose);
  for (int j = 0; j < J::Count; ++j) {
    double inside = 1.0;
    for (const BodyPrimitive& p : primitives)
      inside = std::min(inside, p.signedDistance(pose.joints[j]));
    EXPECT_LT(inside, -0.01) << JointSet::kinectV1().joint(j).name;
  }
}

TEST(BodyModel, GirthScalesFleshNotBones) {
  const BodyModel slim = model(1.75, 0.8);
  const BodyModel broad = model(1.75, 1.3);
  EXPECT_DOUBLE_EQ(slim.boneLength(J::ElbowLeft), broad.boneLength(J::ElbowLeft));
  EXPECT_NEAR(broad.flesh().thigh / slim.flesh().thigh, 1.3 / 0.8, 1e-12);
  EXPECT_NEAR(broad.flesh().chest.x() / slim.flesh().chest.x(), 1.3 / 0.8, 1e-12);
}

TEST(BodyModel, RejectsImplausibleParameters) {
  EXPECT_FALSE(BodyModel::create({0.5, 1.0}).isOk());
  EXPECT_FALSE(BodyModel::create({1.75, 3.0}).isOk());
  EXPECT_FALSE(BodyModel::create({std::nan(""), 1.0}).isOk());
}

TEST(BodyKinematics, AnglesKeepBoneLengthsAndPlantedFeet) {
  const BodyModel body = model();
  PoseAngles angles = restPose(body);
  BodyPose rest;
  poseBody(body, angles, rest);
  angles.rootOffset = {0.02, -0.15, -0.03};  // squat
  angles.lean = 10 * kDeg;
  angles.left.abduction = 90 * kDeg;
  angles.right.flexion = 120 * kDeg;
  angles.right.elbow = 60 * kDeg;
  angles.spineTwist = 15 * kDeg;
  BodyPose squat;
  poseBody(body, angles, squat);
  EXPECT_TRUE(squat.legsReached);
  for (int j = 1; j < J::Count; ++j) {
    const int parent = JointSet::kinectV1().parent(j);
    EXPECT_NEAR((squat.joints[j] - squat.joints[parent]).norm(), body.boneLength(j), 1e-12);
  }
  for (int j : {static_cast<int>(J::AnkleLeft), static_cast<int>(J::FootLeft),
                static_cast<int>(J::AnkleRight), static_cast<int>(J::FootRight)}) {
    EXPECT_NEAR((squat.joints[j] - rest.joints[j]).norm(), 0.0, 1e-9);
  }
  // Knees bend forward, the left arm points sideways to the person's left (+x), the right
  // arm forward and up.
  EXPECT_GT(squat.joints[J::KneeLeft].z(), rest.joints[J::KneeLeft].z() + 0.05);
  const Eigen::Vector3d leftArm = squat.joints[J::ElbowLeft] - squat.joints[J::ShoulderLeft];
  EXPECT_GT(leftArm.normalized().x(), 0.9);
  EXPECT_GT(squat.joints[J::HandRight].y(), squat.joints[J::ShoulderRight].y());
  EXPECT_GT(squat.joints[J::HandRight].z(), squat.joints[J::ShoulderRight].z());
}

TEST(BodyKinematics, WideStanceSinksTheHipsSoLegsStillReach) {
  const BodyModel body = model();
  PoseAngles angles = restPose(body);
  angles.stanceHalfWidth = 0.2;
  angles.rootOffset.y() = -standingDropForStance(body, angles.stanceHalfWidth);
  BodyPose pose;
  poseBody(body, angles, pose);
  EXPECT_TRUE(pose.legsReached);
  EXPECT_GT(standingDropForStance(body, 0.2), 0.0);
  EXPECT_NEAR(standingDropForStance(body, body.defaultStanceHalfWidth()), 0.0, 1e-12);
}

}  // namespace
}  // namespace segue
