#include "segue/capture/DepthFrame.h"

#include <gtest/gtest.h>

namespace segue {
namespace {

Intrinsics small() {
  Intrinsics k;
  k.width = 4;
  k.height = 3;
  k.fx = 2.0;
  k.fy = 4.0;
  k.cx = 1.5;
  k.cy = 1.0;
  return k;
}

TEST(DepthFrame, CloudMatchesHandComputedPoints) {
  DepthFrame frame(small());
  frame.at(0, 0) = 1000;  // u=0, v=0, 1 m
  frame.at(3, 2) = 2500;  // u=3, v=2, 2.5 m
  const auto points = depthToCloud(frame);
  ASSERT_EQ(points.size(), 2U);
  // x = (u - cx) z / fx, y = (v - cy) z / fy
  EXPECT_FLOAT_EQ(points[0].x(), (0 - 1.5F) * 1.0F / 2.0F);
  EXPECT_FLOAT_EQ(points[0].y(), (0 - 1.0F) * 1.0F / 4.0F);
  EXPECT_FLOAT_EQ(points[0].z(), 1.0F);
  EXPECT_FLOAT_EQ(points[1].x(), (3 - 1.5F) * 2.5F / 2.0F);
  EXPECT_FLOAT_EQ(points[1].y(), (2 - 1.0F) * 2.5F / 4.0F);
  EXPECT_FLOAT_EQ(points[1].z(), 2.5F);
}

TEST(DepthFrame, CloudHonoursDepthRangeAndStride) {
  DepthFrame frame(small());
  for (auto& d : frame.millimetres()) d = 1500;
  frame.at(1, 1) = 4000;
  CloudOptions near;
  near.maxDepthMetres = 3.0;
  EXPECT_EQ(depthToCloud(frame, near).size(), 11U);
  CloudOptions strided;
  strided.stride = 2;
  EXPECT_EQ(depthToCloud(frame, strided).size(), 4U);  // u in {0,2}, v in {0,2}
  EXPECT_EQ(frame.validPixelCount(), 12);
}

TEST(DepthFrame, ProjectInvertsUnproject) {
  const Intrinsics k = Intrinsics::kinectV1();
  const Eigen::Vector3f p = k.unproject(100.0, 400.0, 2.0);
  const Eigen::Vector2d uv = k.project(p);
  EXPECT_NEAR(uv.x(), 100.0, 1e-4);
  EXPECT_NEAR(uv.y(), 400.0, 1e-4);
}

TEST(Intrinsics, ValidateRejectsNonsense) {
  Intrinsics k;
  EXPECT_TRUE(k.validate().isOk());
  k.fx = 0;
  EXPECT_FALSE(k.validate().isOk());
  k = Intrinsics{};
  k.width = -3;
  EXPECT_FALSE(k.validate().isOk());
}

}  // namespace
}  // namespace segue
