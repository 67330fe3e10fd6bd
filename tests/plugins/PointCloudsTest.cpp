#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <set>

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

  // Its rgba field is the camera's image, registered pixel for pixel: a colour stream.
  ASSERT_TRUE(cloud->hasColour());
  auto capture = openPointCloudSequence({file}, {}, "five_people", 1U << 24U);
  ASSERT_TRUE(capture) << capture.status().describe();
  ASSERT_TRUE(capture->hasColour());
  EXPECT_TRUE(capture->colourRegisteredToDepth());
  EXPECT_TRUE(capture->validate().isOk());
  auto colour = capture->colourFrame(0);
  ASSERT_TRUE(colour) << colour.status().describe();
  ASSERT_EQ(colour->width(), 640);
  ASSERT_EQ(colour->height(), 480);
  EXPECT_TRUE(std::equal(colour->rgb().begin(), colour->rgb().end(), cloud->rgb.begin()));
  // A photograph, not a blank: nearly every pixel has some colour, and many distinct ones.
  std::int64_t black = 0;
  std::set<std::uint32_t> distinct;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const std::uint8_t* rgb = colour->pixel(u, v);
      if (rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 0) ++black;
      distinct.insert((std::uint32_t{rgb[0]} << 16U) | (std::uint32_t{rgb[1]} << 8U) | rgb[2]);
    }
  }
  EXPECT_LT(black, 640 * 480 / 100);
  EXPECT_GT(distinct.size(), 10000U);
}

TEST(PointCloud, AColouredPlyGivesEachPixelItsNearestPointsColour) {
  test::ScratchDir scratch("ply-colour");
  const auto writePly = [&](const std::filesystem::path& file, bool colour) {
    std::ofstream out(file);
    out << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\n";
    if (colour) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    out << "end_header\n";
    const char* points[3] = {"0 0 2", "0 0 1.5", "0.5 0 1"};
    const char* colours[3] = {" 255 0 0", " 0 255 0", " 10 20 30"};
    for (int i = 0; i < 3; ++i)
      out << points[i] << (colour ? colours[i] : "") << "\n";
  };
  writePly(scratch / "frame1.ply", true);
  writePly(scratch / "frame2.ply", false);
  PointCloudSequenceOptions options;
  options.intrinsics = Intrinsics{4, 3, 2.0, 2.0, 1.0, 1.0};
  auto capture = openPointCloudSequence({scratch / "frame1.ply", scratch / "frame2.ply"}, options,
                                        "ply", 1U << 20U);
  ASSERT_TRUE(capture) << capture.status().describe();
  ASSERT_TRUE(capture->hasColour());
  EXPECT_TRUE(capture->colourRegisteredToDepth());
  auto colour = capture->colourFrame(0);
  ASSERT_TRUE(colour) << colour.status().describe();
  EXPECT_EQ(colour->width(), 4);
  const auto rgbAt = [&](int u, int v) {
    const std::uint8_t* p = colour->pixel(u, v);
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  EXPECT_EQ(rgbAt(1, 1), (std::array<int, 3>{0, 255, 0}));  // the nearer point on the axis
  EXPECT_EQ(rgbAt(2, 1), (std::array<int, 3>{10, 20, 30}));
  EXPECT_EQ(rgbAt(0, 0), (std::array<int, 3>{0, 0, 0}));  // no point: black
  // A later frame without colour: its colour is an error naming the file, its depth still reads.
  auto missing = capture->colourFrame(1);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.status().describe().find("frame2.ply"), std::string::npos)
      << missing.status().describe();
  EXPECT_NE(missing.status().describe().find("has no colour"), std::string::npos);
  EXPECT_TRUE(capture->depthFrame(1));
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

// A cloud stored as one column (WIDTH 1, HEIGHT n: PCL's colored_cloud.pcd) is a list of points,
// projected like any unorganised cloud, not a one-pixel-wide camera.
TEST(PointCloud, ASingleColumnIsAListOfPoints) {
  test::ScratchDir scratch("column");
  const auto file = scratch / "column.pcd";
  std::ofstream(file) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                         "WIDTH 1\nHEIGHT 3\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                         "0 0 2\n0.1 0 2\n0 0.1 2\n";
  auto cloud = readPointCloudFile(file);
  ASSERT_TRUE(cloud) << cloud.status().describe();
  EXPECT_FALSE(cloud->organised());
  auto capture = openPointCloudSequence({file}, {}, "column", 1U << 20U);
  ASSERT_TRUE(capture) << capture.status().describe();
  auto depth = capture->depthFrame(0);
  ASSERT_TRUE(depth) << depth.status().describe();
  EXPECT_EQ((*depth)->validPixelCount(), 3);
}

// Clouds no depth camera made are refused with what is wrong and what Segue opens instead.
TEST(PointCloud, CloudsNoCameraMadeAreRefusedSayingWhy) {
  test::ScratchDir scratch("not-camera");
  // An organised grid whose points all lie on one ray: no pinhole camera spreads them over pixels.
  const auto ray = scratch / "ray.pcd";
  {
    std::ofstream out(ray);
    out << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n"
           "HEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA ascii\n";
    for (int k = 1; k <= 6; ++k)
      out << 0.1 * k << " " << 0.1 * k << " " << k << "\n";
  }
  auto refused = openPointCloudSequence({ray}, {}, "ray", 1U << 20U);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.status().code(), StatusCode::Unsupported);
  EXPECT_NE(refused.status().message().find(
                "not a depth camera's cloud: its points do not lie on its 3 x 2 pixel grid as a "
                "pinhole camera sees them (too few distinct points in front of the camera). Segue "
                "opens clouds a depth camera made"),
            std::string::npos)
      << refused.status().describe();
  EXPECT_NE(refused.status().describe().find("ray.pcd"), std::string::npos);

  // A descriptor cloud: no coordinates at all.
  const auto normals = scratch / "normals.pcd";
  std::ofstream(normals) << "VERSION 0.7\nFIELDS normal_x normal_y normal_z\nSIZE 4 4 4\n"
                            "TYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n0 0 1\n";
  auto noPoints = readPointCloudFile(normals);
  ASSERT_FALSE(noPoints);
  EXPECT_NE(noPoints.status().message().find(
                "cloud has no x y z fields (its fields: normal_x normal_y normal_z): a feature or "
                "image cloud, not points in space"),
            std::string::npos)
      << noPoints.status().describe();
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
