// The depth-only fit on synthetic captures with something between the camera and the person
// (docs/fitting.md, section 5): a pillar hiding the right arm, a table hiding the lower legs.
// The fit stays at the level measured there (with margin), every frame it cannot fit says why,
// and no joint comes out undefined.

#include <gtest/gtest.h>

#include <cmath>

#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

using J = SynthJoint;

struct OccludedFit {
  SyntheticCapture made;
  SkeletonFit fit;
  const SkeletonTrack& truth() const { return *made.capture.track(TrackRole::GroundTruth); }
};

// A few seconds at 320 x 240, segmented with the sensor skeleton as seeds (which the fit itself
// never sees), fitted from depth alone.
OccludedFit fitBehind(const std::string& motion, double seconds, const Occluder& occluder) {
  SynthSpec spec;
  spec.motion = motion;
  spec.durationSeconds = seconds;
  spec.seed = 77;
  spec.camera.intrinsics =
      Intrinsics{.width = 320, .height = 240, .fx = 262.5, .fy = 262.5, .cx = 159.5, .cy = 119.5};
  spec.occluders = {occluder};
  SyntheticCapture made = makeSyntheticCapture(spec).value();
  const SkeletonTrack& sensor = *made.capture.track(TrackRole::Sensor);
  const PersonCloudSequence clouds =
      segmentCapture(made.capture, sensor, PersonSegmenterOptions{}).value();
  const std::vector<PointSetView> views = pointSetViews(clouds);
  auto fit = fitSkeletonTrack(
      {motion + " occluded", views, sensor.timestamps(), spec.camera.intrinsics, nullptr}, {});
  EXPECT_TRUE(fit) << fit.status().describe();
  return OccludedFit{std::move(made), std::move(fit).value()};
}

struct Measured {
  std::int64_t fitted = 0;
  double mpjpe = 0.0;
};

// Checks every frame's status against its positions and reason; the error over fitted frames.
Measured measure(const OccludedFit& o) {
  const SkeletonTrack& truth = o.truth();
  EXPECT_EQ(o.fit.track.frameCount(), truth.frameCount());
  Measured measured;
  double sum = 0.0;
  std::int64_t samples = 0;
  for (std::int64_t f = 0; f < truth.frameCount(); ++f) {
    const FittedFrame& frame = o.fit.frames[static_cast<std::size_t>(f)];
    for (int j = 0; j < truth.jointCount(); ++j)
      EXPECT_TRUE(o.fit.track.position(f, j).allFinite()) << "frame " << f << " joint " << j;
    if (frame.status == FittedFrameStatus::NotTracked) {
      EXPECT_NE(frame.reason, NotTrackedReason::None) << "frame " << f;
      EXPECT_EQ(o.fit.track.states(f)[0], TrackingState::NotTracked) << "frame " << f;
      continue;
    }
    EXPECT_EQ(frame.reason, NotTrackedReason::None) << "frame " << f;
    ++measured.fitted;
    for (int j = 0; j < truth.jointCount(); ++j) {
      sum += (o.fit.track.position(f, j) - truth.position(f, j)).norm();
      ++samples;
    }
  }
  measured.mpjpe = samples > 0 ? sum / static_cast<double>(samples) : NAN;
  return measured;
}

TEST(OccludedFitting, APillarHidingTheRightArmKeepsMostOfTheFitNearTheTruth) {
  Occluder pillar;  // 2.2 m from the camera, in front of the person's right shoulder and arm
  pillar.shape = Occluder::Shape::Cylinder;
  pillar.distanceMetres = 2.2;
  pillar.lateralMetres = -0.19;
  pillar.radiusMetres = 0.1;
  pillar.heightMetres = 2.5;
  // Three seconds: the arm goes out sideways from behind the pillar and comes back.
  const OccludedFit o = fitBehind("spreading_arms_knees_bent", 3.0, pillar);
  EXPECT_TRUE(o.made.scene->hiddenByOccluder(o.truth().position(10, J::ElbowRight).cast<double>()));
  const Measured m = measure(o);
  // Measured: every frame fitted, 0.139 m (the hidden arm is put in a wrong place).
  EXPECT_GE(m.fitted, o.truth().frameCount() * 9 / 10);
  EXPECT_LT(m.mpjpe, 0.17);
}

TEST(OccludedFitting, ATableHidingTheLowerLegsStopsTheFitWithAReason) {
  Occluder table;  // top at 0.6 m, 1.95-2.35 m from the camera: shanks and feet hidden
  table.distanceMetres = 2.15;
  table.widthMetres = 1.2;
  table.depthMetres = 0.4;
  table.heightMetres = 0.6;
  // A fifth of a second: every frame is re-initialised from every start, which takes a while.
  const OccludedFit o = fitBehind("spreading_arms_knees_bent", 0.2, table);
  EXPECT_TRUE(o.made.scene->hiddenByOccluder(o.truth().position(3, J::AnkleLeft).cast<double>()));
  // Depth alone, the build is calibrated from the height the person's points span, taking the
  // lowest for the soles: behind the table the 1.75 m person comes out about 1.2 m tall. No pose
  // of that body explains the visible points, so every frame fails the loss test on unexplained
  // points and is not tracked, saying so.
  EXPECT_LT(o.fit.summary.heightMetres, 1.4);
  const Measured m = measure(o);
  EXPECT_EQ(m.fitted, 0);
  for (const FittedFrame& frame : o.fit.frames) {
    EXPECT_EQ(frame.reason, NotTrackedReason::PoorFit);
    EXPECT_GT(frame.unexplainedFraction, SkeletonFittingOptions{}.lostUnexplainedFraction);
  }
}

}  // namespace
}  // namespace segue
