// A capture cut to a range of frames: what `--frames a:b` and the timeline's selection export.

#include "segue/capture/FrameRange.h"

#include <gtest/gtest.h>

namespace segue {
namespace {

// 10 frames of a 4 x 2 camera whose depth names the frame (1000 + f mm everywhere), colour
// images of the same, a track whose root x is the frame, markers at 2 and 8, segments 1..3
// and 6..9.
Capture tenFrames() {
  const Intrinsics k{.width = 4, .height = 2, .fx = 3.0, .fy = 3.0, .cx = 1.5, .cy = 0.5};
  std::vector<DepthFrame> depth;
  std::vector<ColourFrame> colour;
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  for (int f = 0; f < 10; ++f) {
    depth.emplace_back(k, std::vector<std::uint16_t>(8, static_cast<std::uint16_t>(1000 + f)));
    ColourFrame image(4, 2);
    image.rgb()[0] = static_cast<std::uint8_t>(f);
    colour.push_back(std::move(image));
    std::vector<Eigen::Vector3f> joints(20, Eigen::Vector3f(static_cast<float>(f), 0.0F, 2.0F));
    track.appendFrame(0.5 + f / 30.0, joints,
                      std::vector<TrackingState>(20, TrackingState::Tracked),
                      std::vector<float>(20, 1.0F));
  }
  Capture capture("take", 30.0);
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(k, std::move(depth)));
  capture.setColourSource(std::make_shared<InMemoryColourSource>(std::move(colour)), true);
  capture.addTrack(std::move(track));
  capture.markers() = {{2, "start"}, {8, "end"}};
  capture.segments() = {{1, 3, "wave"}, {6, 9, "bow"}};
  return capture;
}

TEST(FrameRange, ParsesTheUsualFormsAndRefusesWhatIsNotARangeOfTheCapture) {
  EXPECT_EQ(*parseFrameRange("2:5", 10), (FrameRange{2, 5}));
  EXPECT_EQ(*parseFrameRange("7:", 10), (FrameRange{7, 9}));
  EXPECT_EQ(*parseFrameRange(":3", 10), (FrameRange{0, 3}));
  EXPECT_EQ(*parseFrameRange("4", 10), (FrameRange{4, 4}));
  EXPECT_EQ(parseFrameRange("4:4", 10)->count(), 1);
  for (const char* bad : {"5:2", "3:10", "-1:4", "a:b", "1:2:3", "", "1.5:3"}) {
    auto parsed = parseFrameRange(bad, 10, "--frames");
    EXPECT_FALSE(parsed.isOk()) << bad;
    if (!parsed) {
      EXPECT_NE(parsed.status().message().find("--frames"), std::string::npos);
      EXPECT_NE(parsed.status().message().find("0..9"), std::string::npos)
          << parsed.status().message();
    }
  }
}

TEST(FrameRange, ACutCaptureReadsTheSameFramesWithTimesMarkersAndSegmentsMoved) {
  const Capture capture = tenFrames();
  auto cut = captureFrames(capture, {3, 8});
  ASSERT_TRUE(cut.isOk()) << cut.status().describe();
  EXPECT_EQ(cut->frameCount(), 6);
  EXPECT_EQ(cut->name(), "take");
  EXPECT_TRUE(cut->validate().isOk()) << cut->validate().describe();
  for (int f = 0; f < 5; ++f) {
    auto depth = cut->depthFrame(f);
    ASSERT_TRUE(depth) << depth.status().describe();
    EXPECT_EQ((*depth)->at(0, 0), 1003 + f);
    auto colour = cut->colourFrame(f);
    ASSERT_TRUE(colour);
    EXPECT_EQ(colour->rgb()[0], 3 + f);
    EXPECT_EQ(cut->tracks()[0].position(f, 0).x(), static_cast<float>(3 + f));
    EXPECT_NEAR(cut->tracks()[0].timestamp(f), f / 30.0, 1e-12);  // from 0
  }
  EXPECT_FALSE(cut->depthFrame(6).isOk());
  EXPECT_TRUE(cut->colourRegisteredToDepth());
  EXPECT_EQ(cut->markers(), (std::vector<FrameMarker>{{5, "end"}}));  // 2 is before the range
  EXPECT_EQ(cut->segments(),
            (std::vector<FrameSegment>{{0, 0, "wave"}, {3, 5, "bow"}}));  // clipped
  ASSERT_FALSE(cut->notes().empty());
  EXPECT_EQ(cut->notes().back(), "frames 3..8 of 10");
  EXPECT_FALSE(captureFrames(capture, {8, 10}).isOk());
  EXPECT_FALSE(captureFrames(capture, {4, 3}).isOk());
}

}  // namespace
}  // namespace segue
