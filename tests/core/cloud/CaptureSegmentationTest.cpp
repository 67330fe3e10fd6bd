// Segmenting a whole capture: the floor and wall are found once for the capture, and a frame
// whose person cluster jumps in size against its neighbours is marked as a segmentation glitch
// (not passed on as a skeleton failure).

#include <gtest/gtest.h>

#include <cmath>

#include "segue/analysis/FitAccuracy.h"
#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"

namespace segue {
namespace {

// A level camera 1 m above the floor, a wall at 4 m, and a box "person" 0.5 x 1.7 x 0.3 m at
// 2.5 m; `personWidth` widens the box (a glitch: furniture merged into the person).
DepthFrame stage(const Intrinsics& k, double personWidth) {
  DepthFrame frame(k);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double rx = (u - k.cx) / k.fx;
      const double ry = (v - k.cy) / k.fy;
      double z = 4.0;
      if (ry > 0 && 1.0 / ry < z) z = 1.0 / ry;
      const double xs = rx * 2.5, ys = ry * 2.5;
      if (std::abs(xs) < personWidth / 2 && ys > -0.7 && ys < 1.0) z = std::min(z, 2.5);
      frame.at(u, v) = static_cast<std::uint16_t>(std::lround(z * 1000.0));
    }
  }
  return frame;
}

// 40 frames at 30 fps; frame `glitch` (if any) holds a 3 m wide person. The skeleton: three
// joints down the box's middle.
Capture stageCapture(int glitch) {
  const Intrinsics k{.width = 160, .height = 120, .fx = 142.5, .fy = 142.5, .cx = 80, .cy = 60};
  std::vector<DepthFrame> frames;
  for (int f = 0; f < 40; ++f)
    frames.push_back(stage(k, f == glitch ? 3.0 : 0.5));
  Capture capture("stage", 30.0);
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(k, std::move(frames)));
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  const int joints = JointSet::kinectV1().size();
  std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(joints),
                                         Eigen::Vector3f(0.0F, 0.2F, 2.5F));
  positions[0] = {0.0F, -0.5F, 2.5F};
  positions[1] = {0.0F, 0.9F, 2.5F};
  for (int f = 0; f < 40; ++f) {
    track.appendFrame(
        f / 30.0, positions,
        std::vector<TrackingState>(static_cast<std::size_t>(joints), TrackingState::Tracked),
        std::vector<float>(static_cast<std::size_t>(joints), 1.0F));
  }
  capture.addTrack(std::move(track));
  return capture;
}

TEST(CaptureSegmentation, OneFloorAndWallServeEveryFrame) {
  const Capture capture = stageCapture(-1);
  CaptureSegmentationStatistics stats;
  auto sequence = segmentCapture(capture, *capture.track(TrackRole::Sensor), {}, {}, &stats);
  ASSERT_TRUE(sequence.isOk()) << sequence.status().describe();
  EXPECT_TRUE(stats.captureFloor);
  EXPECT_TRUE(stats.captureWall);
  EXPECT_EQ(stats.failedFrames, 0);
  for (std::int64_t f = 0; f < sequence->frameCount(); ++f) {
    ASSERT_EQ(sequence->outcome(f), FrameSegmentation::Ok) << "frame " << f;
    for (const auto& p : sequence->points(f)) {
      ASSERT_NEAR(p.z(), 2.5F, 0.05F) << "frame " << f << ": floor or wall left in the person";
    }
  }
}

TEST(CaptureSegmentation, AFrameWhosePersonJumpsInSizeIsAnImplausibleSegmentation) {
  const Capture capture = stageCapture(20);
  CaptureSegmentationStatistics stats;
  auto sequence = segmentCapture(capture, *capture.track(TrackRole::Sensor), {}, {}, &stats);
  ASSERT_TRUE(sequence.isOk()) << sequence.status().describe();
  EXPECT_EQ(stats.implausibleFrames, 1);
  EXPECT_EQ(sequence->outcome(20), FrameSegmentation::Implausible);
  EXPECT_EQ(sequence->pointCount(20), 0U);
  EXPECT_EQ(sequence->outcome(19), FrameSegmentation::Ok);
  EXPECT_EQ(sequence->outcome(21), FrameSegmentation::Ok);
  // The fit says why it has no value: the segmentation, not the skeleton.
  const auto views = pointSetViews(*sequence);
  auto fits = fitTrack(*capture.track(TrackRole::Sensor), views, {});
  ASSERT_TRUE(fits.isOk()) << fits.status().describe();
  EXPECT_EQ((*fits)[20].problem, FitProblem::ImplausibleSegmentation);
  EXPECT_TRUE(std::isnan((*fits)[20].distance));
  EXPECT_EQ((*fits)[19].problem, FitProblem::None);
  // Cached and read back, the outcome survives.
  const auto file = std::filesystem::temp_directory_path() / "segue-implausible-clouds.bin";
  ASSERT_TRUE(writePersonCloudSequence(*sequence, file).isOk());
  auto read = readPersonCloudSequence(file);
  ASSERT_TRUE(read.isOk()) << read.status().describe();
  EXPECT_EQ(read->outcome(20), FrameSegmentation::Implausible);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace segue
