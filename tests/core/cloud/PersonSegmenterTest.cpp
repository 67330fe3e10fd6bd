#include "segue/cloud/PersonSegmenter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "TestPaths.h"
#include "segue/cloud/PointCloudFile.h"

namespace segue {
namespace {

Intrinsics skeltrackIntrinsics() {
  Intrinsics k;
  k.fx = k.fy = 580.0;
  k.cx = 320.0;
  k.cy = 240.0;
  return k;
}

TEST(PersonSegmenter, RealKinectFramesGiveOnePersonSizedCluster) {
  SEGUE_REQUIRE_SHARED_DATA("skeltrack_depth", folder);
  const PersonSegmenter segmenter({});
  int frames = 0;
  for (const auto& file : std::filesystem::directory_iterator(folder)) {
    if (file.path().extension() != ".raw") continue;
    ASSERT_EQ(std::filesystem::file_size(file.path()), 640U * 480U * 2U);
    std::vector<std::uint16_t> mm(640 * 480);
    std::ifstream(file.path(), std::ios::binary)
        .read(reinterpret_cast<char*>(mm.data()), 640 * 480 * 2);
    const DepthFrame frame(skeltrackIntrinsics(), mm);
    // No skeleton comes with these frames: the seed is the centroid of all readings.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const auto all = depthToCloud(frame);
    for (const auto& p : all)
      sum += p.cast<double>();
    const Eigen::Vector3f seed = (sum / static_cast<double>(all.size())).cast<float>();
    auto person = segmenter.run(frame, std::span(&seed, 1));
    ASSERT_TRUE(person.isOk()) << file.path() << ": " << person.status().describe();
    const auto& s = person->statistics;
    // Background already removed: nothing is taken for a floor or a wall (the torso is a
    // vertical plane, but a narrow one through the seed).
    EXPECT_FALSE(s.floorFound) << file.path();
    EXPECT_FALSE(s.wallFound) << file.path();
    const ClusterSummary& c = person->clusters[static_cast<std::size_t>(s.chosenCluster)];
    const Eigen::Vector3f extent = c.high - c.low;
    // An upper body in arm poses: 0.6-1.3 m tall, 0.4-1.6 m wide, within 2 m of the camera.
    EXPECT_GT(extent.y(), 0.6F) << file.path();
    EXPECT_LT(extent.y(), 1.3F) << file.path();
    EXPECT_GT(extent.x(), 0.4F) << file.path();
    EXPECT_LT(extent.x(), 1.6F) << file.path();
    EXPECT_GT(person->points.size(), 1000U) << file.path();
    EXPECT_LT(c.centroid.z(), 2.0F);
    EXPECT_GT(s.milliseconds, 0.0);
    ++frames;
  }
  EXPECT_EQ(frames, 12);
}

TEST(PersonSegmenter, FivePeopleAreFoundAndTheOneNearestTheSeedIsChosen) {
  SEGUE_REQUIRE_SHARED_DATA("pcl_cloud/five_people.pcd", file);
  auto cloud = readPointCloudFile(file);
  ASSERT_TRUE(cloud.isOk()) << cloud.status().describe();
  EXPECT_EQ(cloud->width, 640);
  EXPECT_EQ(cloud->height, 480);
  EXPECT_EQ(cloud->points.size(), 239075U);
  PersonSegmenterOptions options;
  options.maxDepthMetres = 4.0;
  options.splitPeople = true;  // two of the five stand shoulder to shoulder
  const PersonSegmenter segmenter(options);
  const Eigen::Vector3f anywhere(0.0F, 0.0F, 2.5F);
  auto scene = segmenter.run(cloud->points, std::span(&anywhere, 1));
  ASSERT_TRUE(scene.isOk()) << scene.status().describe();
  EXPECT_TRUE(scene->statistics.floorFound);
  std::vector<Eigen::Vector3f> people;
  for (const ClusterSummary& c : scene->clusters) {
    // Standing people: 1.4-2.0 m tall along the camera's down axis, at most 1 m across.
    const Eigen::Vector3f extent = c.high - c.low;
    if (extent.y() > 1.4F && extent.y() < 2.0F && extent.x() < 1.0F && c.points > 1000) {
      people.push_back(c.centroid);
    }
  }
  ASSERT_EQ(people.size(), 5U);
  for (std::size_t i = 0; i < people.size(); ++i) {
    // A seed 15 cm off the person's centroid picks that person.
    const Eigen::Vector3f seed = people[i] + Eigen::Vector3f(0.1F, -0.1F, 0.05F);
    auto chosen = segmenter.run(cloud->points, std::span(&seed, 1));
    ASSERT_TRUE(chosen.isOk());
    const auto& c = chosen->clusters[static_cast<std::size_t>(chosen->statistics.chosenCluster)];
    // The planes removed may differ with the seed (their clearance from it), so the same
    // person can come out a few points larger or smaller: nearest person, within 5 cm.
    std::size_t nearest = 0;
    for (std::size_t k = 1; k < people.size(); ++k) {
      if ((people[k] - c.centroid).norm() < (people[nearest] - c.centroid).norm()) nearest = k;
    }
    EXPECT_EQ(nearest, i);
    EXPECT_LT((c.centroid - people[i]).norm(), 0.05F) << "person " << i;
  }
}

// A synthetic organised frame: floor 1 m below a level camera, a wall at 4 m, and a box-shaped
// "person" 0.5 x 1.7 x 0.3 m standing on the floor at 2.5 m.
DepthFrame stage(Intrinsics k) {
  DepthFrame frame(k);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double rx = (u - k.cx) / k.fx;
      const double ry = (v - k.cy) / k.fy;
      double z = 4.0;                            // wall
      if (ry > 0 && 1.0 / ry < z) z = 1.0 / ry;  // floor y = 1
      const double xs = rx * 2.5, ys = ry * 2.5;
      if (std::abs(xs) < 0.25 && ys > -0.7 && ys < 1.0) z = std::min(z, 2.5);
      frame.at(u, v) = static_cast<std::uint16_t>(std::lround(z * 1000.0));
    }
  }
  return frame;
}

TEST(PersonSegmenter, FloorAndWallGoAndThePersonStays) {
  const DepthFrame frame = stage(Intrinsics::kinectV1());
  const PersonSegmenter segmenter({});
  const Eigen::Vector3f seeds[] = {{0, -0.5F, 2.5F}, {0, 0.2F, 2.5F}, {0, 0.9F, 2.5F}};
  auto person = segmenter.run(frame, seeds);
  ASSERT_TRUE(person.isOk()) << person.status().describe();
  const auto& s = person->statistics;
  EXPECT_TRUE(s.floorFound);
  EXPECT_TRUE(s.wallFound);
  EXPECT_NEAR(std::abs(s.floorPlane[1]), 1.0, 0.01);  // normal along y
  EXPECT_NEAR(std::abs(s.wallPlane[2]), 1.0, 0.01);   // normal along z
  std::int64_t onFloor = 0;
  for (const auto& p : person->points) {
    EXPECT_NEAR(p.z(), 2.5F, 0.05F);
    onFloor += p.y() > 0.95F ? 1 : 0;
  }
  // The box's front face, 0.5 x 1.7 m at 2 cm: ~2000 cells; the band near the floor is gone.
  EXPECT_GT(person->points.size(), 1500U);
  EXPECT_EQ(onFloor, 0);
}

// Hands held in front of the belly hide the pelvis: the legs come apart from the upper body in
// the cloud. Both hold skeleton seeds, so both are the person; a chair the hand is near is not.
TEST(PersonSegmenter, TheClustersASkeletonSpansAreOnePerson) {
  std::vector<Eigen::Vector3f> points;
  auto slab = [&](float x0, float x1, float y0, float y1, float z) {
    for (float x = x0; x <= x1; x += 0.02F)
      for (float y = y0; y <= y1; y += 0.02F)
        points.emplace_back(x, y, z);
  };
  slab(-0.2F, 0.2F, -0.9F, 0.0F, 2.5F);   // upper body
  slab(-0.15F, 0.15F, 0.1F, 0.9F, 2.6F);  // legs, 10 cm below and behind
  slab(0.6F, 0.9F, 0.5F, 0.9F, 2.5F);     // a chair
  const Eigen::Vector3f seeds[] = {
      {0, -0.8F, 2.55F},     {0, -0.5F, 2.55F},   {0, -0.2F, 2.55F},    {-0.15F, -0.4F, 2.55F},
      {0.15F, -0.4F, 2.55F}, {0.5F, 0.6F, 2.5F},  // a hand reaching towards the chair
      {-0.1F, 0.3F, 2.65F},  {0.1F, 0.3F, 2.65F}, {-0.1F, 0.8F, 2.65F}, {0.1F, 0.8F, 2.65F}};
  PersonSegmenterOptions options;
  options.removeFloor = options.removeWall = false;
  options.voxelLeafMetres = 0.0;
  auto person = PersonSegmenter(options).run(points, seeds);
  ASSERT_TRUE(person.isOk()) << person.status().describe();
  EXPECT_EQ(person->statistics.joinedClusters, 1);
  float lowest = -1.0F, rightmost = -1.0F;
  for (const Eigen::Vector3f& p : person->points) {
    lowest = std::max(lowest, p.y());
    rightmost = std::max(rightmost, p.x());
  }
  EXPECT_GT(lowest, 0.85F);     // the legs are in
  EXPECT_LT(rightmost, 0.25F);  // the chair is not
  options.joinSeededClusters = false;
  auto alone = PersonSegmenter(options).run(points, seeds);
  ASSERT_TRUE(alone.isOk());
  EXPECT_LT(alone->points.size(), person->points.size());
  EXPECT_EQ(alone->statistics.joinedClusters, 0);
}

TEST(PersonSegmenter, BadInputIsAClearStatus) {
  const PersonSegmenter segmenter({});
  const Eigen::Vector3f seed(0, 0, 2);
  const std::vector<Eigen::Vector3f> none;
  auto empty = segmenter.run(none, std::span(&seed, 1));
  ASSERT_FALSE(empty.isOk());
  EXPECT_NE(empty.status().message().find("no point within"), std::string::npos);
  const std::vector<Eigen::Vector3f> some(100, Eigen::Vector3f(0, 0, 2));
  const Eigen::Vector3f nan(NAN, 0, 0);
  auto noSeed = segmenter.run(some, std::span(&nan, 1));
  ASSERT_FALSE(noSeed.isOk());
  EXPECT_NE(noSeed.status().message().find("no finite seed"), std::string::npos);
  const Eigen::Vector3f far(5, 5, 2);
  auto farSeed = segmenter.run(stage(Intrinsics::kinectV1()), std::span(&far, 1));
  ASSERT_FALSE(farSeed.isOk());
  EXPECT_NE(farSeed.status().message().find("no cluster near"), std::string::npos);
  PersonSegmenterOptions bad;
  bad.voxelLeafMetres = -1;
  EXPECT_FALSE(PersonSegmenter(bad).run(some, std::span(&seed, 1)).isOk());
}

}  // namespace
}  // namespace segue
