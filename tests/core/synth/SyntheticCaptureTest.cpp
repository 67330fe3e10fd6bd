// Whole synthetic captures: structure, determinism, exact bone lengths, and the depth frame
// turned into a cloud showing the person in front of floor and wall where the truth says.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

using J = SynthJoint;

SynthSpec specFor(const std::string& motion, double seconds, std::uint64_t seed = 1) {
  SynthSpec spec;
  spec.motion = motion;
  spec.durationSeconds = seconds;
  spec.seed = seed;
  return spec;
}

// A quarter-size camera with the same field of view: determinism does not depend on size, and
// the tests stay quick in unoptimised builds.
SynthSpec small(SynthSpec spec) {
  spec.camera.intrinsics = {160, 120, 131.25, 131.25, 79.5, 59.5};
  return spec;
}

SyntheticCapture make(const SynthSpec& spec) {
  auto made = makeSyntheticCapture(spec);
  EXPECT_TRUE(made.isOk()) << made.status().describe();
  return std::move(made).value();
}

DepthFrame depthOf(const SyntheticCapture& c, std::int64_t frame) {
  auto depth = c.capture.depthFrame(frame);
  EXPECT_TRUE(depth.isOk()) << depth.status().describe();
  return **depth;
}

TEST(SyntheticCapture, HoldsTruthSensorMarkersAndDepth) {
  const SyntheticCapture c = make(specFor("swinging_arms", 12.0));
  const Capture& capture = c.capture;
  EXPECT_EQ(capture.name(), "swinging_arms");
  EXPECT_DOUBLE_EQ(capture.fps(), 30.0);
  EXPECT_EQ(capture.frameCount(), 360);
  EXPECT_TRUE(capture.validate().isOk()) << capture.validate().describe();
  const SkeletonTrack* truth = capture.track(TrackRole::GroundTruth);
  const SkeletonTrack* sensor = capture.track(TrackRole::Sensor);
  ASSERT_NE(truth, nullptr);
  ASSERT_NE(sensor, nullptr);
  EXPECT_EQ(truth->name(), "truth");
  EXPECT_EQ(sensor->name(), "sensor");
  EXPECT_TRUE(truth->jointSet() == JointSet::kinectV1());
  EXPECT_EQ(capture.depthSource()->frameCount(), 360);
  EXPECT_EQ(*capture.intrinsics(), Intrinsics::kinectV1());
  EXPECT_DOUBLE_EQ(truth->timestamp(30), 1.0);

  // One marker per repetition that starts inside the capture, at its first frame.
  const auto starts = c.scene->timeline().repetitionStarts(12.0);
  ASSERT_EQ(capture.markers().size(), starts.size());
  ASSERT_GE(starts.size(), 4U);  // a 2 s swing
  for (std::size_t i = 0; i < starts.size(); ++i) {
    EXPECT_EQ(capture.markers()[i].label, "repetition");
    EXPECT_EQ(capture.markers()[i].frame,
              static_cast<std::int64_t>(std::ceil(starts[i] * 30.0 - 1e-9)));
  }
}

TEST(SyntheticCapture, ColourIsRegisteredToTheDepthPixels) {
  SynthSpec spec = small(specFor("hurray", 1.0, 3));
  spec.colour = true;
  const SyntheticCapture c = make(spec);
  ASSERT_TRUE(c.capture.hasColour());
  EXPECT_TRUE(c.capture.colourRegisteredToDepth());
  EXPECT_TRUE(c.capture.validate().isOk()) << c.capture.validate().describe();
  EXPECT_EQ(c.capture.colourSource()->width(), 160);
  const std::int64_t frame = 10;
  auto colour = c.capture.colourFrame(frame);
  ASSERT_TRUE(colour) << colour.status().describe();
  RenderWorkspace workspace;
  ASSERT_TRUE(c.scene->renderFrame(frame, workspace));
  // Black exactly where the camera sees nothing, never black where it sees a surface.
  for (std::size_t i = 0; i < workspace.surfaces().size(); ++i) {
    const std::uint8_t* rgb = colour->rgb().data() + i * 3;
    const bool black = rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 0;
    ASSERT_EQ(black, workspace.surfaces()[i] == RenderWorkspace::kNoSurface) << "pixel " << i;
  }
  // The head (skin: red over blue) and the chest (shirt: blue over red) where the truth is.
  std::array<Eigen::Vector3d, J::Count> joints;
  c.scene->truthJoints(frame, joints);
  const Intrinsics k = *c.capture.intrinsics();
  const auto pixelAt = [&](const Eigen::Vector3d& joint) {
    const Eigen::Vector2d uv = k.project(joint.cast<float>());
    return colour->pixel(static_cast<int>(std::lround(uv.x())),
                         static_cast<int>(std::lround(uv.y())));
  };
  const std::uint8_t* head = pixelAt(joints[J::Head]);
  EXPECT_GT(head[0], head[2] + 40) << "head pixel " << int(head[0]) << " " << int(head[2]);
  const std::uint8_t* chest = pixelAt(joints[J::ShoulderCenter] * 0.6 + joints[J::Spine] * 0.4);
  EXPECT_GT(chest[2], chest[0] + 40) << "chest pixel " << int(chest[0]) << " " << int(chest[2]);
  // Rendering the same frame again gives the same bits.
  EXPECT_EQ(*c.capture.colourFrame(frame), *colour);
}

TEST(SyntheticCapture, SameSeedSameBitsOtherSeedOtherCapture) {
  const SyntheticCapture a = make(small(specFor("greeting", 4.0, 5)));
  const SyntheticCapture b = make(small(specFor("greeting", 4.0, 5)));
  const SyntheticCapture other = make(small(specFor("greeting", 4.0, 6)));
  for (TrackRole role : {TrackRole::GroundTruth, TrackRole::Sensor}) {
    EXPECT_EQ(a.capture.track(role)->allPositions(), b.capture.track(role)->allPositions());
    EXPECT_NE(a.capture.track(role)->allPositions(), other.capture.track(role)->allPositions());
  }
  for (std::int64_t f : {0, 47, 119}) {
    EXPECT_TRUE(depthOf(a, f) == depthOf(b, f)) << f;
    EXPECT_FALSE(depthOf(a, f) == depthOf(other, f)) << f;
  }
}

TEST(SyntheticCapture, FrameAloneEqualsFrameInSequenceAndInParallel) {
  const SynthSpec spec = small(specFor("hurray", 3.0, 9));
  constexpr int kFrames = 16;
  const SyntheticCapture sequence = make(spec);
  std::vector<DepthFrame> inOrder;
  for (std::int64_t f = 0; f < kFrames; ++f)
    inOrder.push_back(*sequence.capture.depthSource()->read(f));
  // A fresh capture asked for one frame only.
  const SyntheticCapture alone = make(spec);
  EXPECT_TRUE(*alone.capture.depthSource()->read(11) == inOrder[11]);
  // Many frames at once from one source, out of order.
  std::vector<DepthFrame> parallel(kFrames);
  const DepthSource* source = alone.capture.depthSource();
#pragma omp parallel for schedule(dynamic, 1)
  for (int f = kFrames - 1; f >= 0; --f)
    parallel[static_cast<std::size_t>(f)] = *source->read(f);
  for (std::size_t f = 0; f < kFrames; ++f)
    EXPECT_TRUE(parallel[f] == inOrder[f]) << f;
  // Frames differ from one another (the person moves, the noise is drawn per frame).
  EXPECT_FALSE(inOrder[3] == inOrder[4]);
}

TEST(SyntheticCapture, TruthBoneLengthsAreConstant) {
  for (const MotionInfo& info : motionCatalogue()) {
    const SyntheticCapture c = make(specFor(info.name, 8.0, 3));
    const SkeletonTrack& truth = *c.capture.track(TrackRole::GroundTruth);
    const BodyModel& body = c.scene->body();
    double worst = 0.0;
    for (std::int64_t f = 0; f < truth.frameCount(); ++f) {
      for (int j = 1; j < J::Count; ++j) {
        const double length = (truth.position(f, j) - truth.position(f, truth.jointSet().parent(j)))
                                  .cast<double>()
                                  .norm();
        worst = std::max(worst, std::abs(length - body.boneLength(j)));
      }
    }
    EXPECT_LT(worst, 1e-5) << info.name;
  }
}

TEST(SyntheticCapture, BadInputIsRefusedWithReasons) {
  SynthSpec spec = specFor("moonwalk", 5.0);
  auto made = makeSyntheticCapture(spec);
  ASSERT_FALSE(made.isOk());
  EXPECT_NE(made.status().message().find("stretching_arms"), std::string::npos);
  spec = specFor("ready", -1.0);
  EXPECT_FALSE(makeSyntheticCapture(spec).isOk());
  spec = specFor("ready", 5.0);
  spec.stage.wallDistanceMetres = 2.7;  // just behind a person at 2.6 m
  EXPECT_FALSE(makeSyntheticCapture(spec).isOk());
  spec = specFor("ready", 5.0);
  spec.camera.intrinsics.width = 0;
  EXPECT_FALSE(makeSyntheticCapture(spec).isOk());
  const SyntheticCapture c = make(specFor("ready", 2.0));
  EXPECT_FALSE(c.capture.depthSource()->read(60).isOk());
  EXPECT_FALSE(c.capture.depthSource()->read(-1).isOk());
}

// The person's points: off the floor and nearer than the wall, both known from the scene.
struct SplitCloud {
  std::vector<Eigen::Vector3d> person;
  int floor = 0;
  int wall = 0;
};

SplitCloud split(const SynthScene& scene, const DepthFrame& depth) {
  SplitCloud out;
  const auto planes = scene.planes();
  for (const Eigen::Vector3f& p : depthToCloud(depth)) {
    const Eigen::Vector3d q = p.cast<double>();
    // Noise at 3-4 m is a few centimetres along the ray, plus one disparity step.
    const double aboveFloor = planes[0].signedDistance(q);
    const double beforeWall = planes[1].signedDistance(q);
    if (aboveFloor < 0.06) {
      ++out.floor;
    } else if (beforeWall < 0.25) {
      ++out.wall;
    } else {
      out.person.push_back(q);
    }
  }
  return out;
}

TEST(SyntheticCapture, DepthCloudShowsThePersonWhereTheTruthIs) {
  for (const char* motion : {"ready", "spreading_arms_knees_bent"}) {
    const SyntheticCapture c = make(specFor(motion, 8.0, 4));
    const SynthScene& scene = *c.scene;
    const SkeletonTrack& truth = *c.capture.track(TrackRole::GroundTruth);
    const Plane floor = scene.planes()[0];
    const Eigen::Vector3d up = scene.stage().up();
    const double headRadius = scene.body().flesh().head.y();
    for (std::int64_t frame : {20, 110, 200}) {
      SCOPED_TRACE(std::string(motion) + " frame " + std::to_string(frame));
      const SplitCloud cloud = split(scene, depthOf(c, frame));
      EXPECT_GT(cloud.floor, 10000);
      EXPECT_GT(cloud.wall, 100000);
      ASSERT_GT(cloud.person.size(), 8000U);

      // Height: the highest person point above the floor vs the head joint plus the head's
      // vertical semi-axis.
      double top = -1.0;
      for (const auto& p : cloud.person)
        top = std::max(top, floor.signedDistance(p));
      const Eigen::Vector3d head = truth.position(frame, J::Head).cast<double>();
      const double truthTop = floor.signedDistance(head) + headRadius;
      EXPECT_NEAR(top, truthTop, 0.03);
      // And the lowest person points are the feet, just off the floor.
      double bottom = 10.0;
      for (const auto& p : cloud.person)
        bottom = std::min(bottom, floor.signedDistance(p));
      EXPECT_LT(bottom, 0.1);

      // Horizontal position from the head's points: their mean across the image, and their
      // mean depth plus 2/3 of the head's depth semi-axis (the mean depth of the visible half
      // of an ellipsoid over its image).
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int count = 0;
      for (const auto& p : cloud.person) {
        const Eigen::Vector3d lateral = (p - head) - (p - head).dot(up) * up;
        if (floor.signedDistance(p) > floor.signedDistance(head) - 0.08 &&
            lateral.x() * lateral.x() < 0.15 * 0.15) {
          sum += p;
          ++count;
        }
      }
      ASSERT_GT(count, 300);
      const Eigen::Vector3d headPoints = sum / count;
      const double depthCorrection = 2.0 / 3.0 * scene.body().flesh().head.z();
      EXPECT_NEAR(headPoints.x(), head.x(), 0.03);
      EXPECT_NEAR(headPoints.z() + depthCorrection, head.z(), 0.03);
      // The person stands where the stage puts them: 2.6 m along the floor.
      EXPECT_NEAR(truth.position(frame, J::HipCenter).z(), 2.6, 0.1);
    }
  }
}

// A table in front of the legs: its pixels are nearer than the body they hide, it never enters
// the truth or the sensor track, and an occluder out of view changes no pixel.
TEST(SyntheticCapture, AnOccluderHidesTheLegsAndStaysOutOfTheTruth) {
  const SynthSpec plain = small(specFor("spreading_arms_knees_bent", 1.0, 5));
  SynthSpec withTable = plain;
  withTable.colour = true;
  Occluder table;  // top at 0.6 m, 2.0-2.4 m from the camera: hides the shanks at 2.6 m
  table.distanceMetres = 2.2;
  table.depthMetres = 0.4;
  table.widthMetres = 1.2;
  table.heightMetres = 0.6;
  withTable.occluders = {table};
  const SyntheticCapture a = make(plain);
  const SyntheticCapture b = make(withTable);
  const SkeletonTrack& truthA = *a.capture.track(TrackRole::GroundTruth);
  const SkeletonTrack& truthB = *b.capture.track(TrackRole::GroundTruth);
  const SkeletonTrack& sensorA = *a.capture.track(TrackRole::Sensor);
  const SkeletonTrack& sensorB = *b.capture.track(TrackRole::Sensor);
  for (std::int64_t f = 0; f < truthA.frameCount(); ++f) {
    for (int j = 0; j < J::Count; ++j) {
      ASSERT_EQ(truthA.position(f, j), truthB.position(f, j));
      ASSERT_EQ(sensorA.position(f, j), sensorB.position(f, j));
    }
  }

  const std::int64_t frame = 12;
  RenderWorkspace hiddenView;
  RenderWorkspace openView;
  ASSERT_TRUE(b.scene->renderFrame(frame, hiddenView));
  ASSERT_TRUE(a.scene->renderFrame(frame, openView));
  const Intrinsics k = *b.capture.intrinsics();
  ASSERT_EQ(b.scene->occluderSolids().size(), 1U);
  for (int joint : {static_cast<int>(J::KneeLeft), static_cast<int>(J::AnkleLeft),
                    static_cast<int>(J::AnkleRight)}) {
    const Eigen::Vector3d p = truthB.position(frame, joint).cast<double>();
    EXPECT_TRUE(b.scene->hiddenByOccluder(p)) << joint;
    const Eigen::Vector2d uv = k.project(p.cast<float>());
    const int u = static_cast<int>(std::lround(uv.x()));
    const int v = static_cast<int>(std::lround(uv.y()));
    const auto pixel = static_cast<std::size_t>(v * k.width + u);
    // The table's front face, 2.0 m away, in front of the leg; without it, the leg itself.
    EXPECT_NEAR(hiddenView.exactDepth()[pixel], 2.0, 1e-3) << joint;
    EXPECT_GT(openView.exactDepth()[pixel], 2.45) << joint;
  }
  // The head is never hidden by a table.
  EXPECT_FALSE(b.scene->hiddenByOccluder(truthB.position(frame, J::Head).cast<double>()));

  // The exact render labels the table after the body and the two planes; colour shows wood.
  const RenderWorkspace& workspace = hiddenView;
  const auto colour = b.capture.colourFrame(frame);
  ASSERT_TRUE(colour) << colour.status().describe();
  const int tableLabel = kBodyPrimitiveCount + 2;
  std::int64_t tablePixels = 0;
  for (std::size_t i = 0; i < workspace.surfaces().size(); ++i) {
    if (workspace.surfaces()[i] != tableLabel) continue;
    ++tablePixels;
    const std::uint8_t* rgb = colour->rgb().data() + i * 3;
    EXPECT_GT(rgb[0], rgb[2]);  // brown, not the shirt's blue or the grey wall
  }
  EXPECT_GT(tablePixels, 160 * 120 / 10);

  // An occluder far to the side changes no pixel: the noise draws do not depend on the scene.
  SynthSpec aside = plain;
  Occluder pillar;
  pillar.shape = Occluder::Shape::Cylinder;
  pillar.lateralMetres = 9.0;
  pillar.distanceMetres = 2.0;
  aside.occluders = {pillar};
  const SyntheticCapture c = make(aside);
  EXPECT_EQ(depthOf(c, frame), depthOf(a, frame));
}

}  // namespace
}  // namespace segue
