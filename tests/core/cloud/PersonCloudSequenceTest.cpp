#include "segue/cloud/PersonCloudSequence.h"

#include <gtest/gtest.h>

#include <fstream>

#include "TestPaths.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/cloud/PointCloudFile.h"
#include "segue/util/CacheFolder.h"

namespace segue {
namespace {

TEST(PersonCloudSequence, RoundTripsAndRefusesBrokenFiles) {
  test::ScratchDir dir("pcs");
  PersonCloudSequence sequence;
  sequence.setKey("leaf=0.02");
  sequence.append(std::vector<Eigen::Vector3f>{{1, 2, 3}, {4, 5, 6}}, FrameSegmentation::Ok);
  sequence.append({}, FrameSegmentation::NoPerson);
  sequence.append(std::vector<Eigen::Vector3f>{{7, 8, 9}}, FrameSegmentation::Ok);
  const auto file = dir / "clouds.bin";
  ASSERT_TRUE(writePersonCloudSequence(sequence, file).isOk());
  auto read = readPersonCloudSequence(file);
  ASSERT_TRUE(read.isOk()) << read.status().describe();
  EXPECT_EQ(read->key(), "leaf=0.02");
  ASSERT_EQ(read->frameCount(), 3);
  EXPECT_EQ(read->pointCount(0), 2U);
  EXPECT_EQ(read->pointCount(1), 0U);
  EXPECT_EQ(read->outcome(1), FrameSegmentation::NoPerson);
  EXPECT_EQ(read->points(2)[0], Eigen::Vector3f(7, 8, 9));
  EXPECT_EQ(read->ys(0)[1], 5.0F);

  // Truncated: every size is checked against the length before anything is allocated.
  const auto size = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, size - 4);
  auto truncated = readPersonCloudSequence(file);
  ASSERT_FALSE(truncated.isOk());
  EXPECT_EQ(truncated.status().code(), StatusCode::Malformed);
  std::ofstream(dir / "junk.bin") << "not a cache at all";
  EXPECT_EQ(readPersonCloudSequence(dir / "junk.bin").status().code(), StatusCode::Malformed);
  EXPECT_EQ(readPersonCloudSequence(dir / "absent.bin").status().code(), StatusCode::NotFound);
}

TEST(PersonCloudSequence, CaptureIsSegmentedOnceAndReadBackFromTheCache) {
  // Two frames of a box on a floor; the sensor "skeleton" is three joints on the box.
  Intrinsics k = Intrinsics::kinectV1();
  std::vector<DepthFrame> frames;
  for (int f = 0; f < 2; ++f) {
    DepthFrame frame(k);
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const double ry = (v - k.cy) / k.fy, rx = (u - k.cx) / k.fx;
        double z = ry > 0 ? std::min(4.0, 1.0 / ry) : 4.0;
        if (std::abs(rx * 2.5 - 0.1 * f) < 0.25 && ry * 2.5 > -0.7 && ry * 2.5 < 1.0)
          z = std::min(z, 2.5);
        frame.at(u, v) = static_cast<std::uint16_t>(z * 1000.0);
      }
    }
    frames.push_back(frame);
  }
  Capture capture("box", 30.0);
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(k, frames));
  SkeletonTrack sensor = SkeletonTrack::zeros("sensor", TrackRole::Sensor,
                                              sharedJointSet(JointSet::kinectV1()), 2, 30.0);
  for (std::int64_t f = 0; f < 2; ++f) {
    for (int j = 0; j < 3; ++j) {
      sensor.position(f, j) =
          Eigen::Vector3f(0.1F * static_cast<float>(f), -0.5F + 0.5F * static_cast<float>(j), 2.5F);
      sensor.states(f)[static_cast<std::size_t>(j)] = TrackingState::Tracked;
    }
  }
  test::ScratchDir dir("capture-cache");
  const PersonSegmenterOptions options;
  const auto cacheFile = personCloudCachePath(dir.path(), segmentationKey(options, "sensor"));
  // In the user's cache folder (the tests': the build tree's), never in the capture.
  ASSERT_FALSE(cacheFile.empty());
  EXPECT_EQ(cacheFile.parent_path(), userCacheFolder() / "person-clouds");
  EXPECT_NE(cacheFile.string().rfind(dir.path().string(), 0), 0U);
  bool fromCache = true;
  CaptureSegmentationStatistics stats;
  auto first = loadOrSegmentCapture(capture, sensor, options, cacheFile, {}, &fromCache, &stats);
  ASSERT_TRUE(first.isOk()) << first.status().describe();
  EXPECT_FALSE(fromCache);
  EXPECT_EQ(stats.frames, 2);
  EXPECT_EQ(stats.failedFrames, 0);
  EXPECT_GT(first->pointCount(0), 1000U);
  EXPECT_TRUE(std::filesystem::exists(cacheFile));
  auto second = loadOrSegmentCapture(capture, sensor, options, cacheFile, {}, &fromCache);
  ASSERT_TRUE(second.isOk());
  EXPECT_TRUE(fromCache);
  EXPECT_EQ(second->pointCount(), first->pointCount());
  // Other parameters: another key, another file, segmented afresh.
  PersonSegmenterOptions coarser;
  coarser.voxelLeafMetres = 0.05;
  EXPECT_NE(segmentationKey(coarser, "sensor"), segmentationKey(options, "sensor"));
  auto third = loadOrSegmentCapture(capture, sensor, coarser, cacheFile, {}, &fromCache);
  ASSERT_TRUE(third.isOk());
  EXPECT_FALSE(fromCache);
  EXPECT_LT(third->pointCount(), first->pointCount());
}

TEST(PointCloudFile, PcdAndPlyRoundTrip) {
  test::ScratchDir dir("pointcloud");
  const std::vector<Eigen::Vector3f> points{{0.5F, -1.0F, 2.0F}, {1, 2, 3}};
  for (const char* name : {"cloud.pcd", "cloud.ply"}) {
    ASSERT_TRUE(writePointCloudFile(dir / name, points).isOk()) << name;
    auto read = readPointCloudFile(dir / name);
    ASSERT_TRUE(read.isOk()) << read.status().describe();
    ASSERT_EQ(read->points.size(), 2U);
    EXPECT_EQ(read->points[0], points[0]);
  }
  EXPECT_EQ(writePointCloudFile(dir / "cloud.xyz", points).code(), StatusCode::Unsupported);
  EXPECT_EQ(writePointCloudFile(dir / "empty.pcd", {}).code(), StatusCode::InvalidArgument);
  EXPECT_EQ(readPointCloudFile(dir / "missing.pcd").status().code(), StatusCode::NotFound);
  std::ofstream(dir / "bad.pcd") << "garbage\n";
  EXPECT_EQ(readPointCloudFile(dir / "bad.pcd").status().code(), StatusCode::Malformed);
}

}  // namespace
}  // namespace segue
