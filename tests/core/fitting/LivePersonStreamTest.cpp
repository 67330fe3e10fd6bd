// A person's skeleton from a live source: a depth-only source (as OpenNI2 devices are) gets a
// skeleton fitted frame by frame, near the truth of the synthetic person it plays; a source
// with its own body tracker hands its skeletons through untouched; a source whose clock goes
// back is refused by name.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "segue/fitting/LivePersonStream.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

// Frames of a synthetic capture as a live source delivers them: on the device's clock (which
// starts at an arbitrary time), optionally with the sensor model's skeleton as its tracker's.
class CapturePlayer final : public LivePreview {
 public:
  CapturePlayer(const Capture& capture, bool withSkeletons, double clockStart = 1234.5)
      : capture_(capture), withSkeletons_(withSkeletons), clockStart_(clockStart) {}
  Intrinsics intrinsics() const override { return *capture_.intrinsics(); }
  bool givesSkeletons() const override { return withSkeletons_; }
  Result<LiveSourceFrame> nextFrame(int /*timeoutMilliseconds*/) override {
    if (next_ >= capture_.frameCount()) return Status(StatusCode::IoError, "no frame");
    const std::int64_t f = next_++;
    const SkeletonTrack& sensor = *capture_.track(TrackRole::Sensor);
    LiveSourceFrame frame{.depth = **capture_.depthFrame(f),
                          .timestamp = clockStart_ + sensor.timestamp(f) + timeShift_,
                          .skeleton = std::nullopt};
    if (withSkeletons_) {
      const auto positions = sensor.positions(f);
      const auto states = sensor.states(f);
      frame.skeleton =
          LiveSkeleton{{positions.begin(), positions.end()}, {states.begin(), states.end()}};
    }
    return frame;
  }
  double timeShift_ = 0.0;

 private:
  const Capture& capture_;
  bool withSkeletons_;
  double clockStart_;
  std::int64_t next_ = 0;
};

const SyntheticCapture& played() {
  static const SyntheticCapture capture = [] {
    SynthSpec spec;
    spec.motion = "greeting";
    spec.durationSeconds = 2.0;
    spec.seed = 41;
    spec.camera.intrinsics =
        Intrinsics{.width = 320, .height = 240, .fx = 262.5, .fy = 262.5, .cx = 159.5, .cy = 119.5};
    return makeSyntheticCapture(spec).value();
  }();
  return capture;
}

double frameError(const LivePersonFrame& frame, const SkeletonTrack& truth, std::int64_t f) {
  double sum = 0.0;
  for (std::size_t j = 0; j < frame.joints.size(); ++j)
    sum += static_cast<double>((frame.joints[j] - truth.position(f, static_cast<int>(j))).norm());
  return sum / static_cast<double>(frame.joints.size());
}

TEST(LivePersonStream, ADepthOnlySourceGetsASkeletonFittedToEachFrameNearTheTruth) {
  const Capture& capture = played().capture;
  const SkeletonTrack& truth = *capture.track(TrackRole::GroundTruth);
  auto stream = LivePersonStream::create(std::make_unique<CapturePlayer>(capture, false)).value();
  EXPECT_TRUE(stream->fitsSkeletons());
  double sum = 0.0;
  int withSkeleton = 0;
  for (std::int64_t f = 0; f < capture.frameCount(); ++f) {
    auto frame = stream->next(100);
    ASSERT_TRUE(frame.isOk()) << frame.status().describe();
    // Time from the stream's first frame, whatever the device's clock says.
    EXPECT_NEAR(frame->time, truth.timestamp(f) - truth.timestamp(0), 1e-9);
    EXPECT_EQ(frame->source, LiveSkeletonSource::Fitted);
    ASSERT_TRUE(frame->fit.has_value());
    EXPECT_EQ(frame->depth.width(), 320);
    if (!frame->hasSkeleton()) {
      // Only while the build is measured (the first frames) or where the fit gave up.
      EXPECT_TRUE(frame->fit->calibrating ||
                  frame->fit->fit.status == FittedFrameStatus::NotTracked);
      continue;
    }
    ASSERT_EQ(frame->joints.size(), 20U);
    ASSERT_EQ(frame->states.size(), 20U);
    sum += frameError(*frame, truth, f);
    ++withSkeleton;
  }
  std::printf("%d of %lld frames with a fitted skeleton, mean joint error %.4f m\n", withSkeleton,
              static_cast<long long>(capture.frameCount()), sum / withSkeleton);
  // All but the first frames, where the floor and the build are learnt, and a frame or two.
  const int learning =
      LiveSkeletonFitter::kPlaneFrames - 1 + SkeletonFittingOptions{}.calibrationFrameLimit - 1;
  EXPECT_GE(withSkeleton, static_cast<int>(capture.frameCount()) - learning - 2);
  EXPECT_LT(sum / withSkeleton, 0.05);
  EXPECT_EQ(stream->framesRead(), capture.frameCount());
}

TEST(LivePersonStream, ASourceWithItsOwnTrackerIsPassedThroughAndAClockGoingBackIsRefused) {
  const Capture& capture = played().capture;
  const SkeletonTrack& sensor = *capture.track(TrackRole::Sensor);
  auto player = std::make_unique<CapturePlayer>(capture, true);
  CapturePlayer* source = player.get();
  auto stream = LivePersonStream::create(std::move(player)).value();
  EXPECT_FALSE(stream->fitsSkeletons());
  for (std::int64_t f = 0; f < 5; ++f) {
    auto frame = stream->next(100);
    ASSERT_TRUE(frame.isOk()) << frame.status().describe();
    EXPECT_EQ(frame->source, LiveSkeletonSource::Device);
    EXPECT_FALSE(frame->fit.has_value());
    ASSERT_TRUE(frame->hasSkeleton());
    for (int j = 0; j < 20; ++j)
      EXPECT_EQ(frame->joints[static_cast<std::size_t>(j)], sensor.position(f, j));
  }
  source->timeShift_ = -1.0;
  auto back = stream->next(100);
  ASSERT_FALSE(back.isOk());
  EXPECT_NE(back.status().message().find("went back in time"), std::string::npos)
      << back.status().describe();
  // No source at all: refused, not a crash.
  EXPECT_FALSE(LivePersonStream::create(nullptr).isOk());
}

}  // namespace
}  // namespace segue
