#include <gtest/gtest.h>

#include <cmath>

#include "BvhReader.h"
#include "TestPaths.h"

namespace segue::plugins {
namespace {

float boneLength(const SkeletonTrack& track, std::int64_t frame, const char* child) {
  const int joint = *track.jointSet().indexOf(child);
  const int parent = track.jointSet().parent(joint);
  return (track.position(frame, joint) - track.position(frame, parent)).norm();
}

TEST(Bvh, CmuJumpHasPlausibleBonesInMetres) {
  SEGUE_REQUIRE_SHARED_DATA("cmu_bvh/01_01.bvh", file);
  auto bvh = readBvh(file);
  ASSERT_TRUE(bvh) << bvh.status().describe();
  EXPECT_EQ(bvh->frameCount, 2752);
  EXPECT_NEAR(bvh->frameTime, 1.0 / 120.0, 1e-6);
  EXPECT_DOUBLE_EQ(guessMetresPerUnit(*bvh), 0.0564);  // CMU's unit, found from the height
  auto capture = bvhToCapture(*bvh, {}, "01_01");
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_NEAR(capture->fps(), 120.0, 0.01);
  const SkeletonTrack& track = capture->tracks().at(0);
  ASSERT_EQ(track.frameCount(), 2752);
  // 31 joints plus 7 End Sites.
  EXPECT_EQ(track.jointCount(), 38);
  for (std::int64_t f : {0, 1000, 2751}) {
    // Femur: OFFSET (2.44811, -6.72613, 0) = 7.158 units x 0.0564 = 0.4037 m, in every frame
    // (forward kinematics keeps bone lengths).
    EXPECT_NEAR(boneLength(track, f, "LeftLeg"), 0.4037, 1e-3);
    EXPECT_NEAR(boneLength(track, f, "RightLeg"), 0.4189, 1e-3);
    // Shin and upper arm of an adult.
    EXPECT_GT(boneLength(track, f, "LeftFoot"), 0.35);
    EXPECT_LT(boneLength(track, f, "LeftFoot"), 0.5);
    EXPECT_GT(boneLength(track, f, "LeftForeArm"), 0.22);
    EXPECT_LT(boneLength(track, f, "LeftForeArm"), 0.38);
  }
  // Frame 0 is the T-pose: head above the hips (optical y down), the left hand on the image's
  // right (+x) as the figure faces the camera, toe tip to head top about 1.5 m (the file's T-pose).
  const auto& set = track.jointSet();
  const int head = *set.indexOf(Anatomy::Head);
  const int pelvis = *set.indexOf(Anatomy::Pelvis);
  EXPECT_LT(track.position(0, head).y(), track.position(0, pelvis).y() - 0.4F);
  EXPECT_GT(track.position(0, *set.indexOf(Anatomy::WristLeft)).x(),
            track.position(0, *set.indexOf(Anatomy::WristRight)).x() + 1.0F);
  const float height = track.position(0, *set.indexOf("LeftToeBaseEnd")).y() -
                       track.position(0, *set.indexOf("HeadEnd")).y();
  EXPECT_GT(height, 1.4F);
  EXPECT_LT(height, 2.0F);
  // Landmarks for mapping onto Kinect sets: CMU's LeftShoulder is the clavicle.
  EXPECT_EQ(set.joint(*set.indexOf("LeftArm")).anatomy, Anatomy::ShoulderLeft);
  EXPECT_EQ(set.joint(*set.indexOf("LeftShoulder")).anatomy, Anatomy::Other);
  EXPECT_EQ(set.joint(*set.indexOf("RightUpLeg")).anatomy, Anatomy::HipRight);
}

TEST(Bvh, DazWalkInCentimetresWithZxyRotations) {
  SEGUE_REQUIRE_SHARED_DATA("cmu_bvh/05_01_dazfriendly.bvh", file);
  auto bvh = readBvh(file);
  ASSERT_TRUE(bvh) << bvh.status().describe();
  EXPECT_EQ(bvh->frameCount, 599);
  EXPECT_DOUBLE_EQ(guessMetresPerUnit(*bvh), 0.01);
  auto capture = bvhToCapture(*bvh, {}, "05_01");
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_NEAR(capture->fps(), 25.0, 1e-9);
  const SkeletonTrack& track = capture->tracks().at(0);
  const auto& set = track.jointSet();
  EXPECT_EQ(set.joint(*set.indexOf("lshoulder")).anatomy, Anatomy::ShoulderLeft);
  EXPECT_EQ(set.joint(*set.indexOf("lknee")).anatomy, Anatomy::KneeLeft);
  EXPECT_EQ(set.joint(*set.indexOf("hip")).anatomy, Anatomy::Pelvis);
  for (std::int64_t f : {0, 300, 598}) {
    EXPECT_GT(boneLength(track, f, "lknee"), 0.35) << f;  // femur
    EXPECT_LT(boneLength(track, f, "lknee"), 0.5) << f;
    EXPECT_GT(boneLength(track, f, "lfoot"), 0.33) << f;  // shin
    EXPECT_LT(boneLength(track, f, "lfoot"), 0.5) << f;
    EXPECT_LT(track.position(f, *set.indexOf("head")).y(),
              track.position(f, *set.indexOf("hip")).y() - 0.4F);
  }
}

// Rotation order matters: the same angles in ZXY and XYZ order put the child elsewhere.
TEST(Bvh, ChannelOrderIsTheOrderOfApplication) {
  const std::string hierarchy =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "%ORDER%\n JOINT B\n {\n  OFFSET 0 1 0\n  CHANNELS 0\n  End Site\n  {\n   OFFSET 0 0 0\n  "
      "}\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3 90 90 0\n";
  auto withOrder = [&](const std::string& order) {
    std::string text = hierarchy;
    text.replace(text.find("%ORDER%"), 7, order);
    return text;
  };
  // R = Rz(90) Rx(90): (0,1,0) -> Rx -> (0,0,1) -> Rz -> (0,0,1).
  auto zx = parseBvh(withOrder("Zrotation Xrotation Yrotation"), "zx.bvh");
  ASSERT_TRUE(zx) << zx.status().describe();
  std::vector<Eigen::Vector3d> p;
  zx->globalPositions(0, p, /*withEndSites=*/true);
  ASSERT_EQ(p.size(), 3U);
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(p[1].isApprox(Eigen::Vector3d(1, 2, 4), 1e-9)) << p[1].transpose();
  // R = Rx(90) Rz(90): (0,1,0) -> Rz -> (-1,0,0) -> Rx -> (-1,0,0).
  auto xz = parseBvh(withOrder("Xrotation Zrotation Yrotation"), "xz.bvh");
  ASSERT_TRUE(xz);
  xz->globalPositions(0, p, /*withEndSites=*/true);
  EXPECT_TRUE(p[1].isApprox(Eigen::Vector3d(0, 2, 3), 1e-9)) << p[1].transpose();

  // Into the optical frame at 1 cm per unit, 3 m in front of the camera: (x, -y, 3 - z).
  auto capture = bvhToCapture(*zx, {.metresPerUnit = 0.01}, "zx");
  ASSERT_TRUE(capture);
  EXPECT_TRUE(capture->tracks()[0].position(0, 1).isApprox(Eigen::Vector3f(0.01F, -0.02F, 2.96F)));
  EXPECT_DOUBLE_EQ(capture->fps(), 2.0);
}

TEST(Bvh, BadFilesNameTheLineAndWhatWasExpected) {
  auto truncated = parseBvh("HIERARCHY\nROOT A\n{\n OFFSET 0 0", "t.bvh");
  ASSERT_FALSE(truncated);
  EXPECT_EQ(truncated.status().code(), StatusCode::Truncated);
  auto channel =
      parseBvh("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Wrotation\n}\n", "c.bvh");
  ASSERT_FALSE(channel);
  EXPECT_EQ(channel.status().where().line, 5);
  EXPECT_NE(channel.status().message().find("Wrotation"), std::string::npos);
  auto huge = parseBvh(
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\n"
      "MOTION\nFrames: 4000000000000\nFrame Time: 0.1\n0 0 0\n",
      "h.bvh");
  ASSERT_FALSE(huge);
  EXPECT_NE(huge.status().message().find("the file holds"), std::string::npos);
  auto nan = parseBvh(
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n0 nan 0\n",
      "n.bvh");
  ASSERT_FALSE(nan);
  EXPECT_EQ(nan.status().where().frame, 0);
}

}  // namespace
}  // namespace segue::plugins
