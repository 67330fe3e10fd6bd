// Segue's virtual camera driver through the real OpenNI2 library: a capture written in the
// native format is announced as a live device, streamed frame by frame, recorded by Segue into
// a capture and by openni::Recorder into an .oni file, and every recorded frame is exactly one
// of the capture's frames, in order; so is every colour frame. The program runs with
// LD_LIBRARY_PATH set to the build
// tree's OpenNI2 folder (openni2/), where OpenNI2 finds the driver.

#include <gtest/gtest.h>

#include <cmath>

#include <cstdlib>

#include "OniRecording.h"
#include "OpenNi2Device.h"
#include "OpenNi2TestMain.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/plugin/PluginRegistry.h"

namespace segue::plugins {
namespace {

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr int kSourceFrames = 12;
// The colour camera has its own size, as a Kinect's does.
constexpr int kColourWidth = 96;
constexpr int kColourHeight = 72;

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

// Colour frame f: a gradient whose blue channel is 20 f, so every frame differs.
ColourFrame sourceColour(int f) {
  ColourFrame frame(kColourWidth, kColourHeight);
  for (int v = 0; v < kColourHeight; ++v) {
    for (int u = 0; u < kColourWidth; ++u) {
      auto* pixel = frame.rgb().data() + (static_cast<std::size_t>(v) * kColourWidth + u) * 3;
      pixel[0] = static_cast<std::uint8_t>(u * 2);
      pixel[1] = static_cast<std::uint8_t>(v * 3);
      pixel[2] = static_cast<std::uint8_t>(20 * f);
    }
  }
  return frame;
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
    std::vector<ColourFrame> colour;
    for (int f = 0; f < kSourceFrames; ++f)
      colour.push_back(sourceColour(f));
    // 15 frames/s leaves a reader on a loaded machine 66 ms for each frame.
    Capture capture("played", 15.0);
    capture.setDepthSource(std::make_shared<InMemoryDepthSource>(intrinsics, std::move(frames)));
    // Registered, so the virtual camera plays it with image registration on.
    capture.setColourSource(std::make_shared<InMemoryColourSource>(std::move(colour)), true);
    folder_ = *source_ / "played";
    ASSERT_TRUE(writeNativeCapture(capture, folder_).isOk());
    // The same frames with colour not registered: a camera whose registration is off.
    std::vector<ColourFrame> unregistered{sourceColour(0), sourceColour(1)};
    std::vector<DepthFrame> twoFrames{sourceFrame(intrinsics, 0), sourceFrame(intrinsics, 1)};
    Capture plain("plain", 15.0);
    plain.setDepthSource(std::make_shared<InMemoryDepthSource>(intrinsics, std::move(twoFrames)));
    plain.setColourSource(std::make_shared<InMemoryColourSource>(std::move(unregistered)));
    unregisteredFolder_ = *source_ / "plain";
    ASSERT_TRUE(writeNativeCapture(plain, unregisteredFolder_).isOk());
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

  // Index of the source colour frame equal to `frame`, or -1.
  static int sourceColourIndexOf(const ColourFrame& frame) {
    for (int f = 0; f < kSourceFrames; ++f) {
      if (sourceColour(f) == frame) return f;
    }
    return -1;
  }

  // Every frame is a source frame and the sequence moves forward through the capture
  // (wrapping after the last frame); a loaded machine may drop a frame now and then.
  static void expectSourceFramesInOrder(const std::vector<std::vector<std::uint16_t>>& frames) {
    std::vector<int> indices;
    for (const auto& frame : frames)
      indices.push_back(sourceIndexOf(frame));
    expectIndicesInOrder(indices);
  }

  static void expectIndicesInOrder(const std::vector<int>& indices, bool repeatsAllowed = false) {
    int previous = -1;
    int steps = 0;
    int consecutive = 0;
    for (std::size_t i = 0; i < indices.size(); ++i) {
      const int index = indices[i];
      ASSERT_GE(index, 0) << "frame " << i << " is none of the capture's frames";
      if (previous >= 0) {
        const int step = (index - previous + kSourceFrames) % kSourceFrames;
        if (repeatsAllowed) {
          EXPECT_LE(step, kSourceFrames / 2) << "frame " << i << " goes back";
        } else {
          EXPECT_GT(step, 0) << "frame " << i << " repeats or goes back";
        }
        ++steps;
        if (step == 1 || (repeatsAllowed && step == 0)) ++consecutive;
      }
      previous = index;
    }
    // A reader that kept up with only every other frame would fail this.
    EXPECT_GE(consecutive * 2, steps) << "too many frames dropped";
  }

  static inline test::ScratchDir* source_ = nullptr;
  static inline std::filesystem::path folder_;
  static inline std::filesystem::path unregisteredFolder_;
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
  EXPECT_EQ(depth->fps, 15);
  ASSERT_GE(depth->frames.size(), 25U);
  std::vector<std::vector<std::uint16_t>> fromOni;
  for (std::size_t f = 0; f < depth->frames.size(); ++f) {
    auto frame = readOniDepthFrame(*oni, *depth, static_cast<std::int64_t>(f), k);
    ASSERT_TRUE(frame) << frame.status().describe();
    fromOni.push_back(pixelsOf(*frame));
  }
  expectSourceFramesInOrder(fromOni);

  // The colour stream: the capture's own size, every frame one of the capture's colour frames,
  // moving forward with the depth (each depth frame takes the newest colour frame before it,
  // so a colour frame may serve two depth frames when the streams' ticks drift apart).
  ASSERT_TRUE(live->hasColour());
  EXPECT_TRUE(live->colourRegisteredToDepth()) << "the device's registration is on";
  EXPECT_TRUE(reread->colourRegisteredToDepth());
  EXPECT_EQ(live->colourSource()->width(), kColourWidth);
  EXPECT_EQ(live->colourSource()->height(), kColourHeight);
  std::vector<int> colourIndices;
  int alongside = 0;
  for (std::int64_t f = 0; f < live->frameCount(); ++f) {
    auto colour = live->colourFrame(f);
    ASSERT_TRUE(colour) << colour.status().describe();
    colourIndices.push_back(sourceColourIndexOf(*colour));
    const int depthIndex = sourceIndexOf(recorded[static_cast<std::size_t>(f)]);
    const int lag = (depthIndex - colourIndices.back() + kSourceFrames) % kSourceFrames;
    if (lag <= 1) ++alongside;
  }
  expectIndicesInOrder(colourIndices, true);
  EXPECT_GE(alongside * 3, 30 * 2) << "colour frames lag behind the depth frames";
  EXPECT_EQ(*reread->colourFrame(29), *live->colourFrame(29));

  // openni::Recorder stores the colour stream uncompressed; it decodes to the same frames.
  const OniStream* colour = oni->colour();
  ASSERT_NE(colour, nullptr);
  EXPECT_EQ(colour->codec, "NONE");
  EXPECT_EQ(colour->pixelFormat, 200);
  ASSERT_GE(colour->frames.size(), 25U);
  std::vector<int> oniColourIndices;
  for (std::size_t f = 0; f < colour->frames.size(); ++f) {
    auto frame = readOniColourFrame(*oni, *colour, static_cast<std::int64_t>(f));
    ASSERT_TRUE(frame) << frame.status().describe();
    oniColourIndices.push_back(sourceColourIndexOf(*frame));
  }
  expectIndicesInOrder(oniColourIndices);

  // The oni importer pairs each depth frame with the colour frame recorded nearest to it.
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  auto imported = registry.open(*options.oniFile);
  ASSERT_TRUE(imported) << imported.status().describe();
  ASSERT_TRUE(imported->hasColour());
  // A recording does not say whether registration was on; the researcher does.
  EXPECT_FALSE(imported->colourRegisteredToDepth());
  PluginOptions declaredOptions;
  declaredOptions.set("registered", "1");
  auto declared = registry.open(*options.oniFile, declaredOptions);
  ASSERT_TRUE(declared) << declared.status().describe();
  EXPECT_TRUE(declared->colourRegisteredToDepth());
  EXPECT_TRUE(imported->validate().isOk());
  EXPECT_EQ(imported->colourSource()->frameCount(), imported->depthSource()->frameCount());
  for (std::int64_t f = 0; f < imported->frameCount(); ++f) {
    auto frame = imported->colourFrame(f);
    ASSERT_TRUE(frame) << frame.status().describe();
    EXPECT_GE(sourceColourIndexOf(*frame), 0) << "frame " << f;
  }
}

TEST_F(VirtualCamera, RegistrationIsAskedForAndARefusalIsAnError) {
  LiveRecordingOptions options;
  options.frames = 2;
  options.registration = true;
  auto registered = recordOpenNi2Device("segue-virtual://" + folder_.string(), options);
  ASSERT_TRUE(registered) << registered.status().describe();
  EXPECT_TRUE(registered->colourRegisteredToDepth());

  // A device with registration off that cannot turn it on says so, naming the device.
  const std::string plain = "segue-virtual://" + unregisteredFolder_.string();
  auto refused = recordOpenNi2Device(plain, options);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.status().code(), StatusCode::Unsupported);
  EXPECT_NE(refused.status().describe().find("cannot register its depth to its colour camera"),
            std::string::npos)
      << refused.status().describe();
  EXPECT_NE(refused.status().describe().find(plain), std::string::npos);
  // Not asked for: recorded as it comes, not registered.
  options.registration = false;
  auto asItComes = recordOpenNi2Device(plain, options);
  ASSERT_TRUE(asItComes) << asItComes.status().describe();
  ASSERT_TRUE(asItComes->hasColour());
  EXPECT_FALSE(asItComes->colourRegisteredToDepth());
  // Registration without colour has nothing to register to.
  options.registration = true;
  options.colour = false;
  auto noColour = recordOpenNi2Device("segue-virtual://" + folder_.string(), options);
  ASSERT_FALSE(noColour);
  EXPECT_EQ(noColour.status().code(), StatusCode::InvalidArgument);

  // Through the plugin: the option, and a value that is not 0 or 1.
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  PluginOptions pluginOptions;
  pluginOptions.set("frames", "2");
  pluginOptions.set("registration", "1");
  auto viaPlugin = registry.open("openni2://" + plain, pluginOptions);
  ASSERT_FALSE(viaPlugin);
  EXPECT_EQ(viaPlugin.status().code(), StatusCode::Unsupported);
  pluginOptions.set("registration", "2");
  auto badValue = registry.open("openni2://" + plain, pluginOptions);
  ASSERT_FALSE(badValue);
  EXPECT_NE(badValue.status().describe().find("option registration must be 0 or 1"),
            std::string::npos)
      << badValue.status().describe();
}

TEST_F(VirtualCamera, PreviewStreamsFramesWithoutRecording) {
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  const CaptureImporter* live = registry.importer("openni2_live");
  ASSERT_NE(live, nullptr);
  auto preview = live->openPreview("openni2://segue-virtual://" + folder_.string(), {});
  ASSERT_TRUE(preview) << preview.status().describe();
  EXPECT_EQ((*preview)->intrinsics().width, kWidth);
  EXPECT_FALSE((*preview)->givesSkeletons()) << "OpenNI2 has no body tracker";
  std::vector<std::vector<std::uint16_t>> frames;
  double lastTimestamp = -1.0;
  for (int i = 0; i < 8; ++i) {
    auto frame = (*preview)->nextFrame(2000);
    ASSERT_TRUE(frame) << frame.status().describe();
    frames.push_back(pixelsOf(frame->depth));
    EXPECT_FALSE(frame->skeleton.has_value());
    // The device's clock: whole frame periods apart (the camera plays at the capture's 15
    // frames/s; a slow reader may miss a frame).
    if (lastTimestamp >= 0.0) {
      const double periods = (frame->timestamp - lastTimestamp) * 15.0;
      EXPECT_GE(periods, 0.99);
      EXPECT_NEAR(periods, std::round(periods), 0.01);
    }
    lastTimestamp = frame->timestamp;
  }
  expectSourceFramesInOrder(frames);
  // Through the registry: the importer that claims the source streams it; a source nobody
  // claims is named in the refusal.
  EXPECT_TRUE(registry.openPreview("openni2://segue-virtual://" + folder_.string()));
  auto unclaimed = registry.openPreview("nowhere://camera");
  ASSERT_FALSE(unclaimed);
  EXPECT_EQ(unclaimed.status().code(), StatusCode::NotFound);
  EXPECT_NE(unclaimed.status().describe().find("nowhere://camera"), std::string::npos);
  // A file importer has no preview: a clear refusal.
  auto none = registry.importer("oni")->openPreview("take.oni", {});
  ASSERT_FALSE(none);
  EXPECT_EQ(none.status().code(), StatusCode::Unsupported);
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
