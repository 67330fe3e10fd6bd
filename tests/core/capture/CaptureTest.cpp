#include "segue/capture/Capture.h"

#include <gtest/gtest.h>

#include <atomic>

namespace segue {
namespace {

// Counts reads so tests can see the cache at work.
class CountingSource final : public DepthSource {
 public:
  explicit CountingSource(std::int64_t frames) : frames_(frames) {}
  std::int64_t frameCount() const override { return frames_; }
  Intrinsics intrinsics() const override { return Intrinsics{}; }
  Result<DepthFrame> read(std::int64_t frame) const override {
    ++reads;
    DepthFrame depth(Intrinsics{});
    depth.at(0, 0) = static_cast<std::uint16_t>(frame % 60000 + 1);
    return depth;
  }
  std::string describe() const override { return "counting"; }
  mutable std::atomic<int> reads{0};

 private:
  std::int64_t frames_;
};

TEST(Capture, SeeksAnywhereInConstantMemory) {
  auto source = std::make_shared<CountingSource>(100000);  // ~61 GB if all were held
  Capture capture("long", 30.0);
  const std::size_t budget = 5 * 640 * 480 * 2;
  capture.setDepthSource(source, budget);
  EXPECT_EQ(capture.frameCount(), 100000);
  for (std::int64_t f : {0LL, 99999LL, 50000LL, 7LL, 123LL, 99998LL, 3LL, 4LL}) {
    auto depth = capture.depthFrame(f);
    ASSERT_TRUE(depth.isOk());
    EXPECT_EQ((*depth)->at(0, 0), f % 60000 + 1);
    EXPECT_LE(capture.cache()->bytesHeld(), budget);
  }
  EXPECT_EQ(capture.cache()->framesHeld(), 5U);
}

TEST(Capture, CacheServesRepeatedReads) {
  auto source = std::make_shared<CountingSource>(10);
  Capture capture("short", 30.0);
  capture.setDepthSource(source);
  ASSERT_TRUE(capture.depthFrame(3).isOk());
  ASSERT_TRUE(capture.depthFrame(3).isOk());
  EXPECT_EQ(source->reads.load(), 1);
}

TEST(Capture, OutOfRangeFrameIsAnError) {
  Capture capture("c", 30.0);
  EXPECT_EQ(capture.depthFrame(0).status().code(), StatusCode::NotFound);
  capture.setDepthSource(std::make_shared<CountingSource>(2));
  EXPECT_EQ(capture.depthFrame(2).status().code(), StatusCode::InvalidArgument);
  EXPECT_EQ(capture.depthFrame(-1).status().code(), StatusCode::InvalidArgument);
}

TEST(Capture, ValidateRequiresStreamsToAgree) {
  Capture capture("c", 30.0);
  capture.addTrack(SkeletonTrack::zeros("sensor", TrackRole::Sensor,
                                        sharedJointSet(JointSet::kinectV1()), 5, 30.0));
  EXPECT_TRUE(capture.validate().isOk());
  capture.setDepthSource(std::make_shared<CountingSource>(6));
  EXPECT_EQ(capture.validate().code(), StatusCode::Malformed);
  EXPECT_NE(capture.track(TrackRole::Sensor), nullptr);
  EXPECT_EQ(capture.track(TrackRole::GroundTruth), nullptr);
  EXPECT_NE(capture.track("sensor"), nullptr);
}

}  // namespace
}  // namespace segue
