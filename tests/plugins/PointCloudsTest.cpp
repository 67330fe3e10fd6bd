#include <gtest/gtest.h>

#include <fstream>

#include "PointCloudSequence.h"
#include "TestPaths.h"

namespace segue::plugins {
namespace {

TEST(PointCloud, FivePeopleLoadsWithEveryFinitePoint) {
  SEGUE_REQUIRE_SHARED_DATA("pcl_cloud/five_people.pcd", file);
  auto cloud = readPointCloudFile(file);
  ASSERT_TRUE(cloud) << cloud.status().describe();
  EXPECT_TRUE(cloud->organised());
  EXPECT_EQ(cloud->width, 640);
  EXPECT_EQ(cloud->height, 480);
  // Counted with PCL's reader: about 239k as the data README says, exactly this many.
  EXPECT_EQ(cloud->finiteCount(), 239075);

  // As a depth frame: the organised grid is kept and the fitted camera reprojects every point
  // onto its own pixel.
  auto k = fitIntrinsics(*cloud);
  ASSERT_TRUE(k) << k.status().describe();
  EXPECT_EQ(k->width, 640);
  EXPECT_GT(k->fx, 400.0);
  EXPECT_LT(k->fx, 700.0);
  const DepthFrame depth = cloudToDepth(*cloud, *k);
  EXPECT_EQ(depth.validPixelCount(), cloud->finiteCount());
  double worst = 0.0;
  for (int v = 0; v < 480; v += 7) {
    for (int u = 0; u < 640; u += 7) {
      const Eigen::Vector3f& p = cloud->points[static_cast<std::size_t>(v * 640 + u)];
      if (!p.allFinite()) continue;
      const Eigen::Vector2d pixel = k->project(p);
      worst = std::max({worst, std::abs(pixel.x() - u), std::abs(pixel.y() - v)});
    }
  }
  EXPECT_LT(worst, 1.0);
}

TEST(PointCloud, UnorganisedPlyIsProjectedNearestFirst) {
  test::ScratchDir scratch("ply");
  const auto file = scratch / "frame1.ply";
  std::ofstream(file) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                         "property float y\nproperty float z\nend_header\n"
                         "0 0 2\n0 0 1.5\n0.5 0 1\n";
  auto cloud = readPointCloudFile(file);
  ASSERT_TRUE(cloud) << cloud.status().describe();
  EXPECT_FALSE(cloud->organised());
  EXPECT_EQ(cloud->finiteCount(), 3);
  PointCloudSequenceOptions options;
  options.intrinsics = Intrinsics{4, 3, 2.0, 2.0, 1.0, 1.0};
  auto capture = openPointCloudSequence({file}, options, "ply", 1U << 20U);
  ASSERT_TRUE(capture) << capture.status().describe();
  auto depth = capture->depthFrame(0);
  ASSERT_TRUE(depth);
  EXPECT_EQ((*depth)->at(1, 1), 1500);  // the nearer of the two points on the axis
  EXPECT_EQ((*depth)->at(2, 1), 1000);  // u = 2 * 0.5 / 1 + 1
  EXPECT_EQ((*depth)->validPixelCount(), 2);
}

TEST(PointCloud, GarbageIsADiagnosticNotACrash) {
  test::ScratchDir scratch("bad-pcd");
  std::ofstream(scratch / "bad.pcd") << "VERSION 0.7\nFIELDS x y z\nWIDTH 99999999\nDATA ascii\n";
  auto bad = readPointCloudFile(scratch / "bad.pcd");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().where().file.find("bad.pcd"), std::string::npos);
}

}  // namespace
}  // namespace segue::plugins
