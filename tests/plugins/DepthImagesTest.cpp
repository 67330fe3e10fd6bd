#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "DepthImageFolder.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue::plugins {
namespace {

DepthFolderSettings skeltrackSettings() {
  DepthFolderSettings settings;
  settings.intrinsics = Intrinsics{640, 480, 580.0, 580.0, 320.0, 240.0};
  return settings;
}

double percentile(std::vector<float> values, double fraction) {
  const auto index = static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(index),
                   values.end());
  return values[index];
}

TEST(RawDepth, SkeltrackFramesBecomePersonShapedClouds) {
  SEGUE_REQUIRE_SHARED_DATA("skeltrack_depth", folder);
  auto files = frameFiles(folder, ".raw");
  ASSERT_EQ(files.size(), 12U);
  // Natural order: 82823944 has fewer digits than the rest, so it comes first.
  EXPECT_EQ(files.front().filename(), "depth-data-82823944.raw");
  auto capture = openRawDepthFrames(files, skeltrackSettings(), "skeltrack", 64U << 20U);
  ASSERT_TRUE(capture) << capture.status().describe();
  ASSERT_EQ(capture->frameCount(), 12);

  for (std::int64_t f = 0; f < capture->frameCount(); ++f) {
    auto depth = capture->depthFrame(f);
    ASSERT_TRUE(depth) << depth.status().describe();
    const auto cloud = depthToCloud(**depth);
    ASSERT_GT(cloud.size(), 20000U) << "frame " << f;
    // The person nearest the sensor: points within 0.4 m of the median depth (a second
    // person is partly visible in two frames).
    std::vector<float> z;
    for (const auto& p : cloud)
      z.push_back(p.z());
    const double medianZ = percentile(z, 0.5);
    std::vector<float> xs, ys;
    for (const auto& p : cloud) {
      if (std::abs(p.z() - medianZ) < 0.4) {
        xs.push_back(p.x());
        ys.push_back(p.y());
      }
    }
    const double width = percentile(xs, 0.99) - percentile(xs, 0.01);
    const double height = percentile(ys, 0.99) - percentile(ys, 0.01);
    // An upper body from the head to the bottom of the image, arms anywhere: about a metre
    // tall and between shoulder width and arm span wide, 0.7-2 m from the sensor.
    EXPECT_GT(medianZ, 0.7) << "frame " << f;
    EXPECT_LT(medianZ, 2.0) << "frame " << f;
    EXPECT_GT(height, 0.5) << "frame " << f;
    EXPECT_LT(height, 1.3) << "frame " << f;
    EXPECT_GT(width, 0.35) << "frame " << f;
    EXPECT_LT(width, 1.9) << "frame " << f;
    // Taller than wide only makes sense with arms down; the head is above the image centre.
    EXPECT_LT(percentile(ys, 0.01), 0.0) << "frame " << f;
    if (f == 0) {
      std::cout << "frame 0: " << cloud.size() << " points, person " << width << " x " << height
                << " m at " << medianZ << " m\n";
    }
  }
}

TEST(RawDepth, WrongSizeIsRefusedAtOpenNamingTheFile) {
  test::ScratchDir scratch("raw-depth");
  std::ofstream(scratch / "a.raw", std::ios::binary) << std::string(640 * 480 * 2, '\0');
  std::ofstream(scratch / "b.raw", std::ios::binary) << std::string(1000, '\0');
  auto capture = openRawDepthFrames(frameFiles(scratch.path(), ".raw"), {}, "x", 1U << 20U);
  ASSERT_FALSE(capture);
  EXPECT_EQ(capture.status().where().frame, 1);
  EXPECT_NE(capture.status().where().file.find("b.raw"), std::string::npos);
  EXPECT_NE(capture.status().message().find("1000 bytes"), std::string::npos);
}

TEST(PngDepth, ScaleFiveThousandBecomesMillimetres) {
  test::ScratchDir scratch("png-depth");
  Intrinsics small{4, 2, 3.0, 3.0, 1.5, 0.5};
  DepthFrame stored(small, {0, 5000, 10000, 65535, 1, 2, 3, 4});
  ASSERT_TRUE(writeDepthPng(stored, scratch / "000010.png").isOk());
  ASSERT_TRUE(writeDepthPng(stored, scratch / "000009.png").isOk());
  std::ofstream(scratch / "intrinsics.txt")
      << "# a 4 x 2 test camera\nwidth 4\nheight 2\nfx 3\nfy 3\ncx 1.5\ncy 0.5\ndepth_scale 5000\n";
  auto settings = readIntrinsicsFile(scratch / "intrinsics.txt", {});
  ASSERT_TRUE(settings) << settings.status().describe();
  EXPECT_EQ(settings->intrinsics, small);
  auto files = frameFiles(scratch.path(), ".png");
  ASSERT_EQ(files.size(), 2U);
  EXPECT_EQ(files[0].filename(), "000009.png");
  auto capture = openPngDepthFrames(files, *settings, "tum", 1U << 20U);
  ASSERT_TRUE(capture) << capture.status().describe();
  auto frame = capture->depthFrame(1);
  ASSERT_TRUE(frame);
  // 5000 units per metre: 5000 -> 1000 mm, 65535 -> 13107 mm, 3 -> 0.6 -> 1 mm.
  const auto mm = (*frame)->millimetres();
  EXPECT_EQ(std::vector<std::uint16_t>(mm.begin(), mm.end()),
            (std::vector<std::uint16_t>{0, 1000, 2000, 13107, 0, 0, 1, 1}));

  std::ofstream(scratch / "bad.txt") << "fx fast\n";
  auto bad = readIntrinsicsFile(scratch / "bad.txt", {});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().where().line, 1);
}

}  // namespace
}  // namespace segue::plugins
