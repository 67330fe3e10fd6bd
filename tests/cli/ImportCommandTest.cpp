// `segue import`: a capture in a plugin format, or a live OpenNI2 device (Segue's virtual
// camera playing a capture), written as a native capture folder that reads back the same;
// existing data is never overwritten, and bad options are refused with a message.

#include <gtest/gtest.h>

#include "CliRun.h"
#include "FlatDepthCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/session/Session.h"

namespace segue {
namespace {

using test::shellQuoted;

TEST(ImportCommand, WritesAPluginFormatAsANativeCapture) {
  test::ScratchDir scratch("cli-import");
  const auto source = test::testDataDir() / "ntu" / "two_bodies.skeleton";
  const auto out = scratch / "imported";
  const auto result = test::runSegue(
      "import " + shellQuoted(source) + " --out " + shellQuoted(out) + " -q", scratch.path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("skeleton track"), std::string::npos) << result.out;
  auto capture = readNativeCapture(out);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_GT(capture->frameCount(), 0);
  ASSERT_FALSE(capture->tracks().empty());
  EXPECT_EQ(capture->tracks()[0].jointSet().size(), 25);  // Kinect v2 joints kept

  // A second import into the same folder is refused and leaves it as it was.
  const auto again = test::runSegue(
      "import " + shellQuoted(source) + " --out " + shellQuoted(out) + " -q", scratch.path());
  EXPECT_EQ(again.exitCode, 1);
  EXPECT_NE(again.err.find("exists and is not empty"), std::string::npos) << again.err;
  EXPECT_TRUE(readNativeCapture(out));
}

TEST(ImportCommand, AFrameRangeImportsOnlyThoseFrames) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_10_p06.csv", msrc12);
  test::ScratchDir scratch("cli-import-range");
  const auto out = scratch / "part";
  const auto result = test::runSegue(
      "import " + shellQuoted(msrc12) + " --frames 100:399 --out " + shellQuoted(out) + " -q",
      scratch.path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.err.find("note: frames 100..399 of 3538"), std::string::npos) << result.err;
  auto whole = openCapture(msrc12);
  auto part = readNativeCapture(out);
  ASSERT_TRUE(whole && part) << part.status().describe();
  ASSERT_EQ(part->frameCount(), 300);
  const SkeletonTrack& a = whole->tracks().front();
  const SkeletonTrack& b = part->tracks().front();
  for (std::int64_t f : {0, 150, 299}) {
    for (int j = 0; j < a.jointCount(); ++j) {
      ASSERT_EQ(b.states(f)[static_cast<std::size_t>(j)],
                a.states(f + 100)[static_cast<std::size_t>(j)]);
      if (b.states(f)[static_cast<std::size_t>(j)] != TrackingState::NotTracked) {
        EXPECT_TRUE(b.position(f, j).isApprox(a.position(f + 100, j), 1e-5F)) << f;
      }
    }
  }
  EXPECT_NEAR(b.timestamp(0), 0.0, 1e-9);
  // Markers (MSRC-12 tags) inside the range keep their frames relative to it.
  for (const FrameMarker& marker : part->markers()) {
    EXPECT_GE(marker.frame, 0);
    EXPECT_LT(marker.frame, 300);
  }
}

TEST(ImportCommand, BadOptionsAndSourcesAreRefusedWithAMessage) {
  test::ScratchDir scratch("cli-import-bad");
  const auto out = scratch / "never";
  auto result = test::runSegue("import openni2://Dummy --option frames --out " + shellQuoted(out),
                               scratch.path());
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("key=value"), std::string::npos) << result.err;
  result = test::runSegue(
      "import " + shellQuoted(scratch / "missing.bvh") + " --out " + shellQuoted(out),
      scratch.path());
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("missing.bvh"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

#ifdef SEGUE_VIRTUAL_CAMERA_AVAILABLE
// The live path end to end: OpenNI2 loads Segue's virtual camera (LD_LIBRARY_PATH points at
// the build tree's openni2/ folder), `segue import` records it, and every frame is the
// played capture's.
TEST(ImportCommand, RecordsALiveDeviceThroughOpenNi2) {
  test::ScratchDir scratch("cli-import-live");
  ASSERT_TRUE(test::writeFlatDepthCapture(scratch / "played", 5, 1000, 100).isOk());

  const auto out = scratch / "recorded";
  const auto result = test::runSegue(
      "import openni2://segue-virtual://" + (scratch / "played").string() +
          " --option frames=12 --option record_oni=" + shellQuoted(scratch / "take.oni") +
          " --out " + shellQuoted(out) + " -q",
      scratch.path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  auto recorded = readNativeCapture(out);
  ASSERT_TRUE(recorded) << recorded.status().describe();
  ASSERT_EQ(recorded->frameCount(), 12);
  EXPECT_EQ(recorded->intrinsics()->width, 80);
  for (std::int64_t f = 0; f < 12; ++f) {
    auto frame = recorded->depthFrame(f);
    ASSERT_TRUE(frame);
    const std::uint16_t value = (*frame)->millimetres()[0];
    EXPECT_TRUE(value >= 1000 && value <= 1400 && value % 100 == 0) << "frame " << f;
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(scratch / "take.oni"));
}
#endif

}  // namespace
}  // namespace segue
