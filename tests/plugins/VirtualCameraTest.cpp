// Segue's virtual camera driver through the real OpenNI2 library: a capture written in the
// native format is announced as a live device, streamed frame by frame, recorded by Segue into
// a capture and by openni::Recorder into an .oni file, and every recorded frame is exactly one
// of the capture's frames, in order. The program runs with LD_LIBRARY_PATH set to the build
// tree's OpenNI2 folder (openni2/), where OpenNI2 finds the driver.

#include <gtest/gtest.h>

#include <cstdlib>

#include "OniRecording.h"
#include "OpenNi2Device.h"
#include "OpenNi2TestMain.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue::plugins {
namespace {

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr int kSourceFrames = 12;

// Frame f: a slanted plane 1.2 m + 1 cm per frame away, so every frame differs from the others.
DepthFrame sourceFrame(const Intrinsics& intrinsics, int f) {
  std::vector<std::uint16_t> depth(static_cast<std::size_t>(kWidth * kHeight));
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      depth[static_cast<std::size_t>(v * kWidth + u)] =
          static_cast<std::uint16_t>(1200 + 10 * f + u + (v % 5 == 0 ? 0 : v / 2));
    }
  }
  return DepthFrame(intrinsics, std::move(depth));
}

std::vector<std::uint16_t> pixelsOf(const DepthFrame& frame) {
  return {frame.millimetres().begin(), frame.millimetres().end()};
}

class VirtualCamera : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    source_ = new test::ScratchDir("virtual-camera");
    const Intrinsics intrinsics{
        .width = kWidth, .height = kHeight, .fx = 140.0, .fy = 140.0, .cx = 80.0, .cy = 60.0};
    std::vector<DepthFrame> frames;
    for (int f = 0; f < kSourceFrames; ++f) {
      frames.push_back(sourceFrame(intrinsics, f));
      expected_.push_back(pixelsOf(frames.back()));
    }
    Capture capture("played", 30.0);
    capture.setDepthSource(std::make_shared<InMemoryDepthSource>(intrinsics, std::move(frames)));
    folder_ = *source_ / "played";
    ASSERT_TRUE(writeNativeCapture(capture, folder_).isOk());
    // Read by the driver when OpenNI2 starts (the first OpenNI2 call of this process).
    ::setenv("SEGUE_VIRTUAL_CAMERA", folder_.c_str(), 1);
  }

  // Index of the source frame equal to `pixels`, or -1.
  static int sourceIndexOf(const std::vector<std::uint16_t>& pixels) {
    for (int f = 0; f < kSourceFrames; ++f) {
      if (expected_[static_cast<std::size_t>(f)] == pixels) return f;
    }
    return -1;
  }

  // Every frame is a source frame and the sequence moves forward through the capture
  // (wrapping after the last frame); a loaded machine may drop a frame now and then.
  static void expectSourceFramesInOrder(const std::vector<std::vector<std::uint16_t>>& frames) {
    int previous = -1;
    int steps = 0;
    int consecutive = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const int index = sourceIndexOf(frames[i]);
      ASSERT_GE(index, 0) << "frame " << i << " is none of the capture's frames";
      if (previous >= 0) {
        const int step = (index - previous + kSourceFrames) % kSourceFrames;
        EXPECT_GT(step, 0) << "frame " << i << " repeats or goes back";
        ++steps;
        if (step == 1) ++consecutive;
      }
      previous = index;
    }
    EXPECT_GE(consecutive * 4, steps * 3) << "too many frames dropped";
  }

  static inline test::ScratchDir* source_ = nullptr;
  static inline std::filesystem::path folder_;
  static inline std::vector<std::vector<std::uint16_t>> expected_;
};

TEST_F(VirtualCamera, IsListedAsALiveDevice) {
  auto devices = listOpenNi2Devices();
  ASSERT_TRUE(devices) << devices.status().describe();
  bool found = false;
  for (const auto& device : *devices) {
    if (device.uri == "segue-virtual://" + folder_.string()) {
      found = true;
      EXPECT_EQ(device.vendor, "Segue");
      EXPECT_EQ(device.name, "Virtual camera");
    }
  }
  EXPECT_TRUE(found) << "the virtual camera is not among " << devices->size() << " devices";
}

TEST_F(VirtualCamera, StreamsTheCaptureAndSegueRecordsItToNativeAndOni) {
  test::ScratchDir scratch("virtual-camera-record");
  LiveRecordingOptions options;
  options.frames = 30;  // more than the capture holds: the camera starts it again
  options.oniFile = scratch / "virtual.oni";
  auto live = recordOpenNi2Device("segue-virtual://" + folder_.string(), options);
  ASSERT_TRUE(live) << live.status().describe();
  ASSERT_EQ(live->frameCount(), 30);
  // The stream's field of view gives back the capture's intrinsics.
  const Intrinsics k = *live->intrinsics();
  EXPECT_EQ(k.width, kWidth);
  EXPECT_EQ(k.height, kHeight);
  EXPECT_NEAR(k.fx, 140.0, 1e-3);
  EXPECT_NEAR(k.fy, 140.0, 1e-3);
  EXPECT_DOUBLE_EQ(k.cx, 80.0);

  std::vector<std::vector<std::uint16_t>> recorded;
  for (std::int64_t f = 0; f < live->frameCount(); ++f) {
    auto frame = live->depthFrame(f);
    ASSERT_TRUE(frame) << frame.status().describe();
    recorded.push_back(pixelsOf(**frame));
  }
  expectSourceFramesInOrder(recorded);

  // Native format round trip of what was recorded.
  const auto native = scratch / "recorded";
  ASSERT_TRUE(writeNativeCapture(*live, native).isOk());
  auto reread = readNativeCapture(native);
  ASSERT_TRUE(reread) << reread.status().describe();
  ASSERT_EQ(reread->frameCount(), 30);
  EXPECT_EQ(pixelsOf(**reread->depthFrame(29)), recorded[29]);

  // openni::Recorder's file holds the same stream, frame for frame.
  auto oni = scanOniFile(*options.oniFile);
  ASSERT_TRUE(oni) << oni.status().describe();
  const OniStream* depth = oni->depth();
  ASSERT_NE(depth, nullptr);
  EXPECT_EQ(depth->width, kWidth);
  EXPECT_EQ(depth->height, kHeight);
  EXPECT_EQ(depth->fps, 30);
  ASSERT_GE(depth->frames.size(), 25U);
  std::vector<std::vector<std::uint16_t>> fromOni;
  for (std::size_t f = 0; f < depth->frames.size(); ++f) {
    auto frame = readOniDepthFrame(*oni, *depth, static_cast<std::int64_t>(f), k);
    ASSERT_TRUE(frame) << frame.status().describe();
    fromOni.push_back(pixelsOf(*frame));
  }
  expectSourceFramesInOrder(fromOni);
}

TEST_F(VirtualCamera, AMissingCaptureIsAnErrorNotACrash) {
  LiveRecordingOptions options;
  options.frames = 3;
  auto live = recordOpenNi2Device("segue-virtual:///no/such/capture", options);
  ASSERT_FALSE(live);
  EXPECT_NE(live.status().describe().find("segue-virtual:///no/such/capture"), std::string::npos)
      << live.status().describe();
}

}  // namespace
}  // namespace segue::plugins

int main(int argc, char** argv) {
  return segue::test::runOpenNi2Tests(argc, argv, "virtual_camera_test");
}
