#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "RandomCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

std::string readText(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  std::stringstream text;
  text << stream.rdbuf();
  return text.str();
}

TEST(NativeFormat, RoundTripIsExact) {
  test::RandomCaptureSpec spec;
  spec.seed = 42;
  spec.frames = 9;
  spec.roles = {TrackRole::Sensor, TrackRole::GroundTruth, TrackRole::Reestimated};
  const Capture original = test::makeRandomCapture(spec);
  test::ScratchDir scratch("native-roundtrip");
  const auto folder = scratch / "capture";
  ASSERT_TRUE(writeNativeCapture(original, folder).isOk());
  EXPECT_TRUE(isNativeCapture(folder));

  auto back = readNativeCapture(folder);
  ASSERT_TRUE(back.isOk()) << back.status().describe();
  test::expectSameCapture(original, *back);
  EXPECT_EQ(back->sourcePath(), folder);

  // Writing what was read gives identical files: nothing is lost or reformatted.
  const auto again = scratch / "again";
  ASSERT_TRUE(writeNativeCapture(*back, again).isOk());
  for (const char* file : {"capture.json", "sensor.csv", "truth.csv", "reestimated.csv"}) {
    EXPECT_EQ(readText(folder / file), readText(again / file)) << file;
  }
}

TEST(NativeFormat, RoundTripsSeveralSeedsAndShapes) {
  for (std::uint64_t seed = 100; seed < 104; ++seed) {
    test::RandomCaptureSpec spec;
    spec.seed = seed;
    spec.frames = static_cast<std::int64_t>(seed % 4) + 1;
    spec.depth = seed % 2 == 0;
    spec.width = 7 + static_cast<int>(seed % 3);
    spec.height = 5;
    spec.joints = sharedJointSet(seed % 3 == 0 ? JointSet::kinectV2() : JointSet::openNI());
    const Capture original = test::makeRandomCapture(spec);
    test::ScratchDir scratch("native-seeds");
    ASSERT_TRUE(writeNativeCapture(original, scratch / "c").isOk());
    auto back = readNativeCapture(scratch / "c");
    ASSERT_TRUE(back.isOk()) << back.status().describe();
    test::expectSameCapture(original, *back);
  }
}

TEST(NativeFormat, InlineAndPerTrackJointSetsRoundTrip) {
  auto custom = JointSet::create("three_joint_arm", {{"Shoulder", -1, Anatomy::ShoulderRight},
                                                     {"Elbow", 0, Anatomy::ElbowRight},
                                                     {"Hand", 1, Anatomy::Other}});
  ASSERT_TRUE(custom.isOk());
  auto customShared = std::make_shared<const JointSet>(std::move(custom).value());
  test::SplitMix64 random(5);
  Capture original("arm", 25.0);
  original.addTrack(test::makeRandomTrack(random, "arm", TrackRole::Sensor, customShared, 4));
  original.addTrack(test::makeRandomTrack(random, "full body", TrackRole::Derived,
                                          sharedJointSet(JointSet::kinectV1()), 4));
  test::ScratchDir scratch("native-inline");
  ASSERT_TRUE(writeNativeCapture(original, scratch / "arm").isOk());
  auto back = readNativeCapture(scratch / "arm");
  ASSERT_TRUE(back.isOk()) << back.status().describe();
  test::expectSameCapture(original, *back);
  EXPECT_EQ(back->tracks()[0].jointSet().joint(1).anatomy, Anatomy::ElbowRight);
  EXPECT_TRUE(std::filesystem::exists(scratch / "arm" / "full_body.csv"));
}

TEST(NativeFormat, DepthOnlyAndEmptyCapturesRoundTrip) {
  test::RandomCaptureSpec depthOnly;
  depthOnly.roles = {};
  depthOnly.frames = 3;
  const Capture original = test::makeRandomCapture(depthOnly);
  test::ScratchDir scratch("native-depth-only");
  ASSERT_TRUE(writeNativeCapture(original, scratch / "d").isOk());
  auto back = readNativeCapture(scratch / "d");
  ASSERT_TRUE(back.isOk()) << back.status().describe();
  test::expectSameCapture(original, *back);

  Capture empty("empty", 30.0);
  empty.addTrack(SkeletonTrack::zeros("sensor", TrackRole::Sensor,
                                      sharedJointSet(JointSet::kinectV1()), 0, 30.0));
  ASSERT_TRUE(writeNativeCapture(empty, scratch / "e").isOk());
  auto emptyBack = readNativeCapture(scratch / "e");
  ASSERT_TRUE(emptyBack.isOk()) << emptyBack.status().describe();
  EXPECT_EQ(emptyBack->frameCount(), 0);
  EXPECT_EQ(emptyBack->tracks().size(), 1U);
}

TEST(NativeFormat, FilesFollowTheDocumentedLayout) {
  auto joints = JointSet::create("one", {{"Root", -1, Anatomy::Pelvis}});
  ASSERT_TRUE(joints.isOk());
  SkeletonTrack track("sensor", TrackRole::Sensor,
                      std::make_shared<const JointSet>(std::move(joints).value()));
  const Eigen::Vector3f position(0.1F, -2.5F, 3.0F);
  const TrackingState state = TrackingState::Tracked;
  const float confidence = 0.75F;
  track.appendFrame(0.0, {&position, 1}, {&state, 1}, {&confidence, 1});
  track.appendFrame(1.0 / 30.0, {&position, 1}, {&state, 1}, {&confidence, 1});
  Capture capture("layout", 30.0);
  capture.addTrack(std::move(track));
  const Intrinsics k{.width = 2, .height = 2, .fx = 2.0, .fy = 2.0, .cx = 0.5, .cy = 0.5};
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(
      k, std::vector<DepthFrame>{DepthFrame(k, {1, 2, 3, 4}), DepthFrame(k, {5, 6, 7, 8})}));
  capture.markers().push_back({1, "tag"});

  test::ScratchDir scratch("native-layout");
  ASSERT_TRUE(writeNativeCapture(capture, scratch / "layout").isOk());
  EXPECT_EQ(readText(scratch / "layout" / "sensor.csv"),
            "frame,timestamp,Root_x,Root_y,Root_z,Root_state,Root_conf\n"
            "0,0,0.1,-2.5,3,2,0.75\n"
            "1,0.03333333333333333,0.1,-2.5,3,2,0.75\n");
  EXPECT_TRUE(std::filesystem::exists(scratch / "layout" / "depth" / "000000.png"));
  EXPECT_TRUE(std::filesystem::exists(scratch / "layout" / "depth" / "000001.png"));
  const std::string json = readText(scratch / "layout" / "capture.json");
  for (const char* expected :
       {"\"format\": \"segue-capture\"", "\"version\": 1", "\"fps\": 30.0", "\"frame_count\": 2",
        "\"pattern\": \"%06d.png\"", "\"role\": \"sensor\"", "\"file\": \"sensor.csv\"",
        "\"anatomy\": \"Pelvis\"", "\"label\": \"tag\""}) {
    EXPECT_NE(json.find(expected), std::string::npos) << expected << " in\n" << json;
  }
}

TEST(NativeFormat, DepthIsReadLazily) {
  test::RandomCaptureSpec spec;
  spec.frames = 4;
  const Capture original = test::makeRandomCapture(spec);
  test::ScratchDir scratch("native-lazy");
  const auto folder = scratch / "c";
  ASSERT_TRUE(writeNativeCapture(original, folder).isOk());
  // A damaged frame does not stop the capture from opening: frames are decoded on demand.
  std::ofstream(folder / "depth" / "000002.png", std::ios::trunc) << "damaged";
  auto back = readNativeCapture(folder, 2 * 32 * 24 * 2);
  ASSERT_TRUE(back.isOk()) << back.status().describe();
  EXPECT_EQ(back->cache()->framesHeld(), 0U);
  ASSERT_TRUE(back->depthFrame(1).isOk());
  const auto damaged = back->depthFrame(2);
  ASSERT_EQ(damaged.status().code(), StatusCode::Malformed);
  EXPECT_EQ(damaged.status().where().frame, 2);
  EXPECT_EQ(damaged.status().where().file, (folder / "depth" / "000002.png").string());
  for (std::int64_t f : {0, 1, 3, 0})
    ASSERT_TRUE(back->depthFrame(f).isOk());
  EXPECT_LE(back->cache()->bytesHeld(), 2U * 32 * 24 * 2);
}

TEST(NativeFormat, DepthReadsAreThreadSafe) {
  test::RandomCaptureSpec spec;
  spec.frames = 16;
  spec.roles = {};
  const Capture original = test::makeRandomCapture(spec);
  test::ScratchDir scratch("native-threads");
  ASSERT_TRUE(writeNativeCapture(original, scratch / "c").isOk());
  auto back = readNativeCapture(scratch / "c");
  ASSERT_TRUE(back.isOk());
  std::vector<DepthFrame> expected;
  for (std::int64_t f = 0; f < 16; ++f)
    expected.push_back(*original.depthSource()->read(f));
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 8; ++round) {
        for (std::int64_t f = 0; f < 16; ++f) {
          const std::int64_t frame = (f * (t + 1) + round) % 16;
          auto depth = back->depthSource()->read(frame);
          if (!depth || !(*depth == expected[static_cast<std::size_t>(frame)])) ++mismatches;
        }
      }
    });
  }
  for (auto& thread : threads)
    thread.join();
  EXPECT_EQ(mismatches.load(), 0);
}

}  // namespace
}  // namespace segue
