#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "RandomCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

// Fails on one frame, as a renderer or a damaged source would.
class FailingSource final : public DepthSource {
 public:
  FailingSource(std::int64_t frames, std::int64_t failAt) : frames_(frames), failAt_(failAt) {}
  std::int64_t frameCount() const override { return frames_; }
  Intrinsics intrinsics() const override { return kIntrinsics; }
  Result<DepthFrame> read(std::int64_t frame) const override {
    if (frame == failAt_) return Status(StatusCode::IoError, "sensor unplugged");
    return DepthFrame(kIntrinsics, std::vector<std::uint16_t>(16, 1000));
  }
  std::string describe() const override { return "failing source"; }
  static constexpr Intrinsics kIntrinsics{
      .width = 4, .height = 4, .fx = 4, .fy = 4, .cx = 1.5, .cy = 1.5};

 private:
  std::int64_t frames_;
  std::int64_t failAt_;
};

// Only the capture folder itself may be left in its parent: no temporary siblings.
std::vector<std::string> entries(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

Capture smallCapture(std::uint64_t seed) {
  test::RandomCaptureSpec spec;
  spec.seed = seed;
  spec.frames = 3;
  spec.width = 6;
  spec.height = 4;
  return test::makeRandomCapture(spec);
}

TEST(NativeCaptureWriter, RefusesToReplaceWithoutOverwrite) {
  test::ScratchDir scratch("writer-exists");
  ASSERT_TRUE(writeNativeCapture(smallCapture(1), scratch / "c").isOk());
  const Status second = writeNativeCapture(smallCapture(2), scratch / "c");
  EXPECT_EQ(second.code(), StatusCode::InvalidArgument);
  EXPECT_NE(second.message().find("overwrite"), std::string::npos);
  auto back = readNativeCapture(scratch / "c");
  ASSERT_TRUE(back.isOk());
  test::expectSameCapture(smallCapture(1), *back);
}

TEST(NativeCaptureWriter, OverwriteReplacesAndLeavesNothingBehind) {
  test::ScratchDir scratch("writer-overwrite");
  ASSERT_TRUE(writeNativeCapture(smallCapture(1), scratch / "c").isOk());
  ASSERT_TRUE(writeNativeCapture(smallCapture(2), scratch / "c", {.overwrite = true}).isOk());
  auto back = readNativeCapture(scratch / "c");
  ASSERT_TRUE(back.isOk());
  test::expectSameCapture(smallCapture(2), *back);
  EXPECT_EQ(entries(scratch.path()), std::vector<std::string>{"c"});
}

TEST(NativeCaptureWriter, OverwriteCanRewriteACaptureFromItsOwnFolder) {
  test::ScratchDir scratch("writer-in-place");
  ASSERT_TRUE(writeNativeCapture(smallCapture(3), scratch / "c").isOk());
  auto opened = readNativeCapture(scratch / "c");
  ASSERT_TRUE(opened.isOk());
  opened->markers().push_back({1, "added"});
  ASSERT_TRUE(writeNativeCapture(*opened, scratch / "c", {.overwrite = true}).isOk());
  auto back = readNativeCapture(scratch / "c");
  ASSERT_TRUE(back.isOk());
  EXPECT_EQ(back->markers().back().label, "added");
  test::expectSameTrack(smallCapture(3).tracks()[0], back->tracks()[0]);
}

TEST(NativeCaptureWriter, NeverReplacesAFolderThatIsNotACapture) {
  test::ScratchDir scratch("writer-foreign");
  std::filesystem::create_directories(scratch / "documents");
  std::ofstream(scratch / "documents" / "thesis.tex") << "precious";
  const Status status =
      writeNativeCapture(smallCapture(1), scratch / "documents", {.overwrite = true});
  EXPECT_EQ(status.code(), StatusCode::InvalidArgument);
  EXPECT_TRUE(std::filesystem::exists(scratch / "documents" / "thesis.tex"));
}

TEST(NativeCaptureWriter, FailedWriteLeavesNoFolderAndKeepsThePreviousOne) {
  test::ScratchDir scratch("writer-failure");
  Capture failing("failing", 30.0);
  failing.setDepthSource(std::make_shared<FailingSource>(5, 3));
  const Status status = writeNativeCapture(failing, scratch / "new");
  EXPECT_EQ(status.code(), StatusCode::IoError);
  EXPECT_EQ(status.where().frame, 3);
  EXPECT_NE(status.describe().find("sensor unplugged"), std::string::npos);
  EXPECT_TRUE(entries(scratch.path()).empty());

  ASSERT_TRUE(writeNativeCapture(smallCapture(4), scratch / "old").isOk());
  EXPECT_FALSE(writeNativeCapture(failing, scratch / "old", {.overwrite = true}).isOk());
  EXPECT_EQ(entries(scratch.path()), std::vector<std::string>{"old"});
  auto back = readNativeCapture(scratch / "old");
  ASSERT_TRUE(back.isOk());
  test::expectSameCapture(smallCapture(4), *back);
}

TEST(NativeCaptureWriter, CancellationStopsAndCleansUp) {
  test::ScratchDir scratch("writer-cancel");
  CancellationToken token;
  int reports = 0;
  ProgressReporter progress(
      [&](double, std::string_view) {
        if (++reports == 2) token.cancel();
      },
      token);
  Capture capture("long", 30.0);
  capture.setDepthSource(std::make_shared<FailingSource>(50, -1));
  EXPECT_EQ(writeNativeCapture(capture, scratch / "c", {}, progress).code(), StatusCode::Cancelled);
  EXPECT_TRUE(entries(scratch.path()).empty());
}

TEST(NativeCaptureWriter, ReportsProgressToCompletion) {
  test::ScratchDir scratch("writer-progress");
  double last = -1.0;
  bool increasing = true;
  ProgressReporter progress(
      [&](double fraction, std::string_view) {
        increasing = increasing && fraction >= last;
        last = fraction;
      },
      {});
  ASSERT_TRUE(writeNativeCapture(smallCapture(1), scratch / "c", {}, progress).isOk());
  EXPECT_TRUE(increasing);
  EXPECT_DOUBLE_EQ(last, 1.0);
}

TEST(NativeCaptureWriter, RejectsWhatTheFormatCannotHold) {
  test::ScratchDir scratch("writer-invalid");
  Capture capture = smallCapture(1);
  SkeletonTrack& sensor = capture.tracks()[0];
  sensor.states(1)[4] = TrackingState::NotTracked;
  sensor.position(1, 4).x() = std::nanf("");
  const Status nan = writeNativeCapture(capture, scratch / "c");
  EXPECT_EQ(nan.code(), StatusCode::InvalidArgument);
  EXPECT_EQ(nan.where().frame, 1);
  EXPECT_NE(nan.where().field.find("ShoulderLeft"), std::string::npos) << nan.describe();

  Capture uneven = smallCapture(1);
  uneven.tracks()[1].timestamps().pop_back();
  EXPECT_EQ(writeNativeCapture(uneven, scratch / "d").code(), StatusCode::InvalidArgument);

  Capture badMarker = smallCapture(1);
  badMarker.markers().push_back({3, "after the end"});
  EXPECT_EQ(writeNativeCapture(badMarker, scratch / "e").code(), StatusCode::InvalidArgument);
  EXPECT_EQ(writeNativeCapture(smallCapture(1), scratch / "f", {.pngCompressionLevel = 11}).code(),
            StatusCode::InvalidArgument);
  EXPECT_TRUE(entries(scratch.path()).empty());
}

}  // namespace
}  // namespace segue
