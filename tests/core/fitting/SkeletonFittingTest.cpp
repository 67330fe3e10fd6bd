// Whole synthetic captures (rendered depth, sensor and truth skeletons): depth-only tracking
// against ground truth, loss and recovery, frames with nobody, the re-estimation refinement
// against the paper's exemplar method, and the fitted track in the native format.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "TestPaths.h"
#include "segue/analysis/PersonCloudViews.h"
#include "segue/capture/NativeFormat.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/fitting/LiveFitting.h"
#include "segue/fitting/ReestimationRefinement.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

struct Scene {
  SyntheticCapture made;
  PersonCloudSequence clouds;
  std::vector<PointSetView> views;
  const SkeletonTrack& sensor() const { return *made.capture.track(TrackRole::Sensor); }
  const SkeletonTrack& truth() const { return *made.capture.track(TrackRole::GroundTruth); }
  Intrinsics intrinsics() const { return *made.capture.intrinsics(); }
};

// Three seconds of a gymnastic motion at 320 x 240, segmented with the sensor skeleton as seeds
// (the fit itself never sees that skeleton unless a test gives it).
const Scene& scene(const std::string& motion) {
  static std::map<std::string, std::unique_ptr<Scene>> scenes;
  auto& entry = scenes[motion];
  if (!entry) {
    SynthSpec spec;
    spec.motion = motion;
    spec.durationSeconds = 3.0;
    spec.seed = 77;
    spec.camera.intrinsics =
        Intrinsics{.width = 320, .height = 240, .fx = 262.5, .fy = 262.5, .cx = 159.5, .cy = 119.5};
    entry = std::make_unique<Scene>(Scene{makeSyntheticCapture(spec).value(), {}, {}});
    entry->clouds =
        segmentCapture(entry->made.capture, entry->sensor(), PersonSegmenterOptions{}).value();
    entry->views = pointSetViews(entry->clouds);
  }
  return *entry;
}

double meanJointError(const SkeletonTrack& track, const SkeletonTrack& truth, std::int64_t from,
                      std::int64_t to) {
  double sum = 0.0;
  std::int64_t samples = 0;
  for (std::int64_t f = from; f < to; ++f) {
    for (int j = 0; j < track.jointCount(); ++j) {
      if (track.states(f)[static_cast<std::size_t>(j)] == TrackingState::NotTracked) continue;
      sum += static_cast<double>((track.position(f, j) - truth.position(f, j)).norm());
      ++samples;
    }
  }
  return samples > 0 ? sum / static_cast<double>(samples) : 1e9;
}

SkeletonFit depthOnlyFit(const Scene& s, std::span<const PointSetView> views) {
  return fitSkeletonTrack({"scene", views, s.sensor().timestamps(), s.intrinsics(), nullptr}, {})
      .value();
}

TEST(SkeletonFittingTest, DepthOnlyTracksEveryFrameWithinFiveCentimetres) {
  for (const std::string motion : {"swinging_arms", "spreading_arms_knees_bent"}) {
    SCOPED_TRACE(motion);
    const Scene& s = scene(motion);
    const SkeletonFit fit = depthOnlyFit(s, s.views);
    ASSERT_EQ(fit.track.frameCount(), s.truth().frameCount());
    EXPECT_EQ(fit.track.role(), TrackRole::Fitted);
    EXPECT_EQ(fit.summary.notTracked, 0);
    // Measured 0.02-0.03 m on these three seconds; the sensor model's skeleton is 0.04-0.06 m off.
    EXPECT_LT(meanJointError(fit.track, s.truth(), 0, fit.track.frameCount()), 0.045);
    EXPECT_FALSE(fit.summary.bonesFromSensor);
    EXPECT_NEAR(fit.summary.heightMetres, 1.75, 0.1);  // the synthetic person's height
  }
}

TEST(SkeletonFittingTest, SensorBonesMakeTheFitCloser) {
  const Scene& s = scene("swinging_arms");
  const SkeletonFit fit =
      fitSkeletonTrack({"scene", s.views, s.sensor().timestamps(), s.intrinsics(), &s.sensor()}, {})
          .value();
  EXPECT_TRUE(fit.summary.bonesFromSensor);
  const double fitted = meanJointError(fit.track, s.truth(), 0, fit.track.frameCount());
  const double sensor = meanJointError(s.sensor(), s.truth(), 0, fit.track.frameCount());
  EXPECT_LT(fitted, 0.04);
  EXPECT_LT(fitted, sensor);
}

TEST(SkeletonFittingTest, RecoversWithinTenFramesAfterThePersonVanishes) {
  const Scene& s = scene("swinging_arms");
  std::vector<PointSetView> views = s.views;
  // Frames 30-34 show nobody; frame 35 shows the person 0.6 m to the side (a wrong cloud).
  for (std::size_t f = 30; f < 35; ++f)
    views[f] = PointSetView{};
  const SkeletonFit fit = depthOnlyFit(s, views);
  for (std::size_t f = 30; f < 35; ++f) {
    EXPECT_EQ(fit.frames[f].status, FittedFrameStatus::NotTracked);
    EXPECT_EQ(fit.frames[f].reason, NotTrackedReason::NoPoints);
    EXPECT_EQ(fit.track.states(static_cast<std::int64_t>(f))[0], TrackingState::NotTracked);
  }
  EXPECT_EQ(fit.frames[35].status, FittedFrameStatus::Reinitialised);
  EXPECT_LT(meanJointError(fit.track, s.truth(), 45, fit.track.frameCount()), 0.045);
}

TEST(SkeletonFittingTest, TooFewPointsAndNobodyAtAll) {
  const Scene& s = scene("swinging_arms");
  std::vector<PointSetView> views = s.views;
  views[10].size = 40;  // a person half out of view
  const SkeletonFit fit = depthOnlyFit(s, views);
  EXPECT_EQ(fit.frames[10].reason, NotTrackedReason::TooFewPoints);
  EXPECT_EQ(fit.frames[11].status, FittedFrameStatus::Reinitialised);

  std::vector<PointSetView> empty(s.views.size());
  const auto nobody =
      fitSkeletonTrack({"empty room", empty, s.sensor().timestamps(), s.intrinsics(), nullptr}, {});
  ASSERT_FALSE(nobody);
  EXPECT_NE(nobody.status().message().find("empty room"), std::string::npos);
  EXPECT_NE(nobody.status().message().find("no frame shows a person"), std::string::npos);
}

TEST(SkeletonFittingTest, RefinementKeepsNearlyEveryFrameAndBeatsTheExemplars) {
  const Scene& s = scene("stretching_arms");
  const ReestimationInput input{"scene", &s.sensor(), s.views, &s.truth()};
  // At 0.103 m the exemplars re-estimate a quarter of these frames and reject a sixth (at the
  // paper's 0.1 m they re-estimate none and reject most).
  const ExemplarReestimatorOptions paper{.thresholdMetres = 0.103};
  ReestimationResult result = ExemplarReestimator(paper).run(std::span(&input, 1)).value();
  const CaptureReestimationSummary before = result.captures[0].summary;
  const SkeletonTrack exemplarTrack = result.captures[0].track;
  const std::vector<FrameReestimation> exemplarFrames = result.captures[0].frames;
  const std::optional<Intrinsics> intrinsics = s.intrinsics();
  const RefinementStatistics statistics =
      refineReestimation(std::span(&input, 1), std::span(&intrinsics, 1), {}, result).value();
  const CaptureReestimationSummary& after = result.captures[0].summary;
  EXPECT_GT(statistics.refined, 0);
  EXPECT_EQ(after.refined, statistics.refined);
  EXPECT_GE(after.fractionValidAfter(), 0.9);
  EXPECT_GT(after.fractionValidAfter(), before.fractionValidAfter());
  // On the frames the exemplars re-estimated, the refined skeletons lie closer to the truth.
  double exemplarError = 0.0, refinedError = 0.0;
  int frames = 0;
  for (std::size_t f = 0; f < exemplarFrames.size(); ++f) {
    if (exemplarFrames[f].status != FrameStatus::Reestimated) continue;
    const auto frame = static_cast<std::int64_t>(f);
    exemplarError += meanJointError(exemplarTrack, s.truth(), frame, frame + 1);
    refinedError += meanJointError(result.captures[0].track, s.truth(), frame, frame + 1);
    ++frames;
  }
  ASSERT_GT(frames, 0);
  EXPECT_LT(refinedError, exemplarError);
  // Refined frames carry the fitted skeleton, tracked, in the re-estimated track.
  for (std::size_t f = 0; f < result.captures[0].frames.size(); ++f) {
    if (result.captures[0].frames[f].status != FrameStatus::Refined) continue;
    EXPECT_EQ(result.captures[0].track.states(static_cast<std::int64_t>(f))[0],
              TrackingState::Tracked);
  }
}

TEST(SkeletonFittingTest, ThePaperAcceptanceRejectsCorrectSkeletons) {
  // The paper's 0.1 m nearest-joint test fails the true skeleton on every frame of the synthetic
  // person (docs/fitting.md): under it, refinement can only accept skeletons pulled to the skin.
  const Scene& s = scene("stretching_arms");
  const auto truthFits = fitTrack(s.truth(), s.views, FitOptions{});
  ASSERT_TRUE(truthFits);
  for (const FrameFit& fit : *truthFits)
    EXPECT_FALSE(fit.passes(0.1));
  const ReestimationInput input{"scene", &s.sensor(), s.views, &s.truth()};
  ReestimationResult result = ExemplarReestimator({}).run(std::span(&input, 1)).value();
  const std::optional<Intrinsics> intrinsics = s.intrinsics();
  RefinementOptions options;
  options.acceptance = RefinementAcceptance::PaperMeasure;
  const RefinementStatistics statistics =
      refineReestimation(std::span(&input, 1), std::span(&intrinsics, 1), options, result).value();
  EXPECT_LT(statistics.refined, statistics.attempted / 10);
}

TEST(SkeletonFittingTest, TheFittedTrackRoundTripsThroughTheNativeFormat) {
  const Scene& s = scene("swinging_arms");
  SkeletonFit fit = depthOnlyFit(s, s.views);
  Capture capture("fitted round trip", s.made.capture.fps());
  capture.addTrack(fit.track);
  test::ScratchDir scratch("fitted-round-trip");
  const std::filesystem::path folder = scratch / "capture";
  ASSERT_TRUE(writeNativeCapture(capture, folder).isOk());
  const Capture read = readNativeCapture(folder).value();
  const SkeletonTrack* back = read.track(TrackRole::Fitted);
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->name(), "fitted");
  ASSERT_EQ(back->frameCount(), fit.track.frameCount());
  for (std::int64_t f = 0; f < back->frameCount(); f += 7) {
    for (int j = 0; j < back->jointCount(); ++j) {
      EXPECT_NEAR((back->position(f, j) - fit.track.position(f, j)).norm(), 0.0F, 1e-4F);
      EXPECT_EQ(back->states(f)[static_cast<std::size_t>(j)],
                fit.track.states(f)[static_cast<std::size_t>(j)]);
    }
  }
}

// A capture's depth frames streamed one at a time into the live fitter (`blank`: frames
// replaced by an empty image, the person gone), collected as a track.
struct LiveRun {
  SkeletonTrack track{"live", TrackRole::Fitted, sharedJointSet(JointSet::kinectV1())};
  std::vector<LiveFit> fits;
};
LiveRun streamLive(const Scene& s, std::int64_t blankFrom = -1, std::int64_t blankTo = -1) {
  LiveRun run;
  auto fitter = LiveSkeletonFitter::create({}).value();
  const std::vector<float> ones(20, 1.0F);
  for (std::int64_t f = 0; f < s.truth().frameCount(); ++f) {
    const bool blank = f >= blankFrom && f < blankTo;
    const DepthFrame empty(s.intrinsics());
    const DepthFrame& frame = blank ? empty : **s.made.capture.depthFrame(f);
    LiveFit fit = fitter->next(frame, s.sensor().timestamp(f)).value();
    run.track.appendFrame(fit.timestamp, fit.joints, fit.states, ones);
    run.fits.push_back(std::move(fit));
  }
  return run;
}

TEST(LiveSkeletonFitter, FollowsAStreamFrameByFrameAsCloselyAsTheWholeCapturesFit) {
  const Scene& s = scene("swinging_arms");
  const LiveRun live = streamLive(s);
  // The floor and wall are learnt on the first ten frames, then the build is measured on the
  // next frames with a person (five, the calibration limit); all of them are shown as
  // calibrating, and every frame after is fitted.
  int calibrating = 0, fitted = 0;
  for (const LiveFit& fit : live.fits) {
    calibrating += fit.calibrating ? 1 : 0;
    fitted += fit.fit.status != FittedFrameStatus::NotTracked ? 1 : 0;
  }
  EXPECT_EQ(calibrating, LiveSkeletonFitter::kPlaneFrames - 1 +
                             SkeletonFittingOptions{}.calibrationFrameLimit - 1);
  EXPECT_GE(fitted, static_cast<int>(live.fits.size()) - calibrating - 2);
  const SkeletonFit whole = depthOnlyFit(s, s.views);
  const double liveError = meanJointError(live.track, s.truth(), 0, live.track.frameCount());
  const double wholeError = meanJointError(whole.track, s.truth(), 0, whole.track.frameCount());
  std::printf("live fit: %d calibrating, %d of %zu fitted, MPJPE %.4f m (whole capture %.4f m)\n",
              calibrating, fitted, live.fits.size(), liveError, wholeError);
  EXPECT_LT(liveError, 0.05);
  // The stream segments each frame around the last fit instead of the sensor's skeleton.
  EXPECT_LT(liveError, wholeError + 0.01) << "whole capture " << wholeError;
}

TEST(LiveSkeletonFitter, APersonWhoLeavesIsNotTrackedAndIsFollowedAgainOnReturn) {
  const Scene& s = scene("swinging_arms");
  const LiveRun live = streamLive(s, 40, 46);
  for (std::int64_t f = 40; f < 46; ++f) {
    EXPECT_EQ(live.fits[static_cast<std::size_t>(f)].fit.status, FittedFrameStatus::NotTracked);
    EXPECT_EQ(live.fits[static_cast<std::size_t>(f)].fit.reason, NotTrackedReason::NoPoints);
  }
  // Back within ten frames, and within 5 cm of the truth from there on.
  std::int64_t back = -1;
  for (std::int64_t f = 46; f < 56 && back < 0; ++f) {
    if (live.fits[static_cast<std::size_t>(f)].fit.status != FittedFrameStatus::NotTracked)
      back = f;
  }
  ASSERT_GE(back, 0) << "not tracked again within 10 frames";
  EXPECT_LT(meanJointError(live.track, s.truth(), back, live.track.frameCount()), 0.05);
  // A stream whose time goes back is refused.
  auto fitter = LiveSkeletonFitter::create({}).value();
  ASSERT_TRUE(fitter->next(**s.made.capture.depthFrame(0), 1.0).isOk());
  const auto late = fitter->next(**s.made.capture.depthFrame(1), 0.5);
  ASSERT_FALSE(late.isOk());
  EXPECT_NE(late.status().message().find("arrived after"), std::string::npos);
}

}  // namespace
}  // namespace segue
