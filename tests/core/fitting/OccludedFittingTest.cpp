// The depth-only fit on synthetic captures with something between the camera and the person
// (docs/fitting.md, section 5): a pillar hiding the right arm, a table hiding the lower legs.
// The build is measured from the floor, limbs behind the occluder are not pushed out of it, the
// fit stays at the level measured there (with margin), every frame it cannot fit says why, and
// no joint comes out undefined.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/fitting/CaptureFitting.h"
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
// never sees), fitted from depth alone: the person's points, the floor and the depth frames
// (occludersFromDepth).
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
  const std::optional<Eigen::Vector4f> floor = personFloor(made.capture, views);
  EXPECT_TRUE(floor.has_value());
  SkeletonFittingOptions options;
  options.occludersFromDepth = true;
  auto fit = fitSkeletonTrack({motion + " occluded", views, sensor.timestamps(),
                               spec.camera.intrinsics, nullptr, floor, made.capture.depthSource()},
                              options);
  EXPECT_TRUE(fit) << fit.status().describe();
  return OccludedFit{std::move(made), std::move(fit).value()};
}

struct Measured {
  std::int64_t fitted = 0;
  double mpjpe = 0.0;
  double seen = 0.0, hidden = 0.0;  // over joints the occluder does not and does hide
};

// Checks every frame's status against its positions and reason; the error over fitted frames.
Measured measure(const OccludedFit& o) {
  const SkeletonTrack& truth = o.truth();
  EXPECT_EQ(o.fit.track.frameCount(), truth.frameCount());
  Measured measured;
  double sum = 0.0, seenSum = 0.0, hiddenSum = 0.0;
  std::int64_t samples = 0, hiddenSamples = 0;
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
      const double e = (o.fit.track.position(f, j) - truth.position(f, j)).norm();
      sum += e;
      ++samples;
      if (o.made.scene->hiddenByOccluder(truth.position(f, j).cast<double>())) {
        hiddenSum += e;
        ++hiddenSamples;
      } else {
        seenSum += e;
      }
    }
  }
  measured.mpjpe = samples > 0 ? sum / static_cast<double>(samples) : NAN;
  measured.hidden = hiddenSamples > 0 ? hiddenSum / static_cast<double>(hiddenSamples) : NAN;
  measured.seen =
      samples > hiddenSamples ? seenSum / static_cast<double>(samples - hiddenSamples) : NAN;
  std::printf("fitted %lld of %lld frames, MPJPE %.3f m, seen joints %.3f m, hidden %.3f m\n",
              static_cast<long long>(measured.fitted), static_cast<long long>(truth.frameCount()),
              measured.mpjpe, measured.seen, measured.hidden);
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
  // Measured: every frame fitted, 0.157 m; the joints the pillar does not hide 0.032 m. Behind
  // the pillar the arm is not pushed into the silhouette any more, but nothing tells a hanging
  // arm from a raised one there: the first frame's fresh start raised it, 0.52 m from the truth,
  // until it came out from behind the pillar (frame 35) and was found within 3 cm.
  EXPECT_GE(m.fitted, o.truth().frameCount() * 9 / 10);
  EXPECT_LT(m.mpjpe, 0.17);
  EXPECT_LT(m.seen, 0.045);
}

TEST(OccludedFitting, BehindATableTheBuildIsMeasuredFromTheFloorAndTheLegsStayBehindIt) {
  Occluder table;  // top at 0.6 m, 1.95-2.35 m from the camera: shanks and feet hidden
  table.distanceMetres = 2.15;
  table.widthMetres = 1.2;
  table.depthMetres = 0.4;
  table.heightMetres = 0.6;
  const OccludedFit o = fitBehind("spreading_arms_knees_bent", 1.5, table);
  EXPECT_TRUE(o.made.scene->hiddenByOccluder(o.truth().position(3, J::AnkleLeft).cast<double>()));
  // The person is seen down to 0.57 m above the floor. Taking the lowest point for the soles
  // made the 1.75 m person 1.21 m tall, and no pose of that body explained the points; measured
  // from the floor, the build is the one the open stage gives (1.72 m).
  EXPECT_NEAR(o.fit.summary.heightMetres, 1.75, 0.06);
  // Measured: 40 of 45 frames fitted (five fail the unexplained-points test), the joints above
  // the table 0.027 m from the truth. The hidden shanks and feet have no points; behind the table
  // they are not in free space, so nothing folds them up into the visible silhouette: 0.103 m.
  const Measured m = measure(o);
  EXPECT_GE(m.fitted, o.truth().frameCount() * 8 / 10);
  EXPECT_LT(m.seen, 0.04);
  EXPECT_LT(m.hidden, 0.15);
}

}  // namespace
}  // namespace segue
