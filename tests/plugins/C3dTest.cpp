// The C3D importer on two real trials (ezc3d's Vicon and Optotrak test files) and on one trial
// written in each processor format and storage (tests/data/c3d/make_c3d_fixtures.py), whose
// every marker position is known.

#include <gtest/gtest.h>

#include <cmath>

#include "C3dReader.h"
#include "TestPaths.h"

namespace segue::plugins {
namespace {

// make_c3d_fixtures.py: marker m of frame f at (100 m + 10 f, 20 m, 1000 + 5 m) mm, Z up;
// LFIN (marker 12) not seen in frame 3; 29 markers (the last unlabelled), 10 frames at 50 Hz.
Eigen::Vector3f labPosition(int f, int m) {
  return {100.0F * static_cast<float>(m) + 10.0F * static_cast<float>(f),
          20.0F * static_cast<float>(m), 1000.0F + 5.0F * static_cast<float>(m)};
}
constexpr int kFixtureMarkers = 29;
constexpr int kLfin = 12;

TEST(C3d, EveryProcessorFormatAndStorageReadsTheSameMarkers) {
  for (const char* name : {"pig_intel_float.c3d", "pig_dec_float.c3d", "pig_mips_int.c3d"}) {
    SCOPED_TRACE(name);
    auto trial = readC3d(test::testDataDir() / "c3d" / name);
    ASSERT_TRUE(trial.isOk()) << trial.status().describe();
    EXPECT_EQ(trial->frames, 10);
    EXPECT_DOUBLE_EQ(trial->rate, 50.0);
    ASSERT_EQ(trial->labels.size(), static_cast<std::size_t>(kFixtureMarkers));
    EXPECT_EQ(trial->labels[0], "LFHD");
    EXPECT_EQ(trial->labels[28], "marker_29");  // an empty label gets a name
    EXPECT_EQ(trial->units, "mm");
    for (int f = 0; f < 10; ++f) {
      for (int m = 0; m < kFixtureMarkers; ++m) {
        const auto sample = static_cast<std::size_t>(f * kFixtureMarkers + m);
        const bool seen = !(f == 3 && m == kLfin);
        ASSERT_EQ(trial->measured[sample] != 0, seen) << "frame " << f << " marker " << m;
        if (seen) {
          ASSERT_TRUE(trial->points[sample].isApprox(labPosition(f, m), 1e-6F))
              << "frame " << f << " marker " << m << ": " << trial->points[sample].transpose();
        }
      }
    }
  }
}

TEST(C3d, PlugInGaitLabelsGiveAKinectSkeletonOfMarkerMeans) {
  auto trial = readC3d(test::testDataDir() / "c3d" / "pig_intel_float.c3d");
  ASSERT_TRUE(trial.isOk()) << trial.status().describe();
  auto capture = c3dToCapture(*trial, "pig");
  ASSERT_TRUE(capture.isOk()) << capture.status().describe();
  ASSERT_EQ(capture->tracks().size(), 2U);
  const SkeletonTrack* landmarks = capture->track(TrackRole::Sensor);
  ASSERT_NE(landmarks, nullptr);
  EXPECT_EQ(landmarks->name(), "landmarks");
  EXPECT_EQ(landmarks->jointSet().name(), "kinect_v1");
  const SkeletonTrack* markers = capture->track("markers");
  ASSERT_NE(markers, nullptr);
  EXPECT_EQ(markers->jointCount(), kFixtureMarkers + 1);  // the centroid root, then the markers
  EXPECT_EQ(markers->jointSet().joint(1).name, "LFHD");

  // Head is the mean of the four head markers (0..3); in the optical frame a lab offset
  // (dx, dy, dz) mm becomes (dx, -dz, dy) / 1000 m (Z up -> -y, the lab's Y away from the viewer).
  const int head = *landmarks->jointSet().indexOf(Anatomy::Head);
  const int hipCentre = *landmarks->jointSet().indexOf(Anatomy::Pelvis);
  for (int f : {0, 7}) {
    const Eigen::Vector3f labHead =
        (labPosition(f, 0) + labPosition(f, 1) + labPosition(f, 2) + labPosition(f, 3)) / 4.0F;
    const Eigen::Vector3f labPelvis =
        (labPosition(f, 18) + labPosition(f, 19) + labPosition(f, 20) + labPosition(f, 21)) / 4.0F;
    const Eigen::Vector3f labOffset = (labHead - labPelvis) / 1000.0F;
    const Eigen::Vector3f offset = landmarks->position(f, head) - landmarks->position(f, hipCentre);
    EXPECT_TRUE(
        offset.isApprox(Eigen::Vector3f(labOffset.x(), -labOffset.z(), labOffset.y()), 1e-4F))
        << offset.transpose();
    // Each marker joint is the marker: LFHD is joint 1.
    const Eigen::Vector3f lfhd = (labPosition(f, 0) - labPelvis) / 1000.0F;
    EXPECT_TRUE((markers->position(f, 1) - landmarks->position(f, hipCentre))
                    .isApprox(Eigen::Vector3f(lfhd.x(), -lfhd.z(), lfhd.y()), 1e-4F));
  }
  // LFIN lost in frame 3: the left hand is not tracked there, the rest is.
  const int handLeft = *landmarks->jointSet().indexOf(Anatomy::HandLeft);
  EXPECT_EQ(landmarks->states(3)[static_cast<std::size_t>(handLeft)], TrackingState::NotTracked);
  EXPECT_EQ(landmarks->states(2)[static_cast<std::size_t>(handLeft)], TrackingState::Tracked);
  EXPECT_EQ(markers->states(3)[kLfin + 1], TrackingState::NotTracked);
  EXPECT_EQ(landmarks->statistics().framesFullyTracked, 9);
  // Placed before the camera: the markers' centre 3 m ahead, the floor 1 m below the camera.
  EXPECT_NEAR(markers->position(0, 0).z(), 3.0F, 0.1F);
  EXPECT_TRUE(capture->validate().isOk());
}

TEST(C3d, TheViconTrialHasItsMarkersRateAndGaps) {
  SEGUE_REQUIRE_SHARED_DATA("c3d/Vicon.c3d", vicon);
  auto trial = readC3d(vicon);
  ASSERT_TRUE(trial.isOk()) << trial.status().describe();
  EXPECT_EQ(trial->processor, "Intel");
  EXPECT_TRUE(trial->floatStorage);
  EXPECT_EQ(trial->frames, 580);
  EXPECT_DOUBLE_EQ(trial->rate, 100.0);
  ASSERT_EQ(trial->labels.size(), 51U);
  EXPECT_EQ(trial->labels[8], "Daphnee:ASISr");
  EXPECT_EQ(trial->labels[50], "Daphnee:LATH");
  std::int64_t unseen = 0;
  for (const std::uint8_t measured : trial->measured)
    unseen += measured == 0 ? 1 : 0;
  EXPECT_EQ(unseen, 305);  // residual words below zero, counted independently of Segue
  // ASISr and ASISl, frame 0, as the file holds them (mm).
  EXPECT_TRUE(trial->points[8].isApprox(Eigen::Vector3f(667.1199F, 305.7993F, 175.2091F), 1e-6F));
  EXPECT_TRUE(trial->points[9].isApprox(Eigen::Vector3f(753.4391F, 75.9487F, 187.7590F), 1e-6F));

  auto capture = c3dToCapture(*trial, "Vicon");
  ASSERT_TRUE(capture.isOk()) << capture.status().describe();
  ASSERT_EQ(capture->tracks().size(), 1U);  // not Plug-in Gait: markers only
  const SkeletonTrack& markers = capture->tracks().front();
  EXPECT_EQ(markers.role(), TrackRole::Sensor);
  // The pelvis is 24.6 cm across, in metres, whatever the axes.
  EXPECT_NEAR((markers.position(0, 9) - markers.position(0, 10)).norm(), 0.24585, 1e-4);
  // Z up: ASISl is 12.6 mm higher than ASISr, so 12.6 mm smaller in y.
  EXPECT_NEAR(markers.position(0, 10).y() - markers.position(0, 9).y(), -0.012550, 1e-5);
  EXPECT_TRUE(capture->validate().isOk());
}

TEST(C3d, TheTruncatedOptotrakTrialIsRefusedUnlessItsCompleteFramesAreAskedFor) {
  SEGUE_REQUIRE_SHARED_DATA("c3d/Optotrak.c3d", optotrak);
  auto refused = readC3d(optotrak);
  ASSERT_FALSE(refused.isOk());
  EXPECT_EQ(refused.status().code(), StatusCode::Truncated);
  const std::string message = refused.status().describe();
  EXPECT_NE(message.find("Optotrak.c3d"), std::string::npos) << message;
  EXPECT_NE(message.find("declares 1149 frames but the file holds data for 29"), std::string::npos)
      << message;
  EXPECT_NE(message.find("truncated=keep"), std::string::npos) << message;

  auto kept = readC3d(optotrak, C3dOptions{.keepTruncated = true});
  ASSERT_TRUE(kept.isOk()) << kept.status().describe();
  EXPECT_EQ(kept->frames, 29);
  EXPECT_EQ(kept->declaredFrames, 1149);
  EXPECT_EQ(kept->labels.size(), 54U);
  EXPECT_DOUBLE_EQ(kept->rate, 30.0);
  EXPECT_FALSE(kept->floatStorage && kept->labels.empty());
}

}  // namespace
}  // namespace segue::plugins
