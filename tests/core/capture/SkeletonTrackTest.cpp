#include "segue/capture/SkeletonTrack.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace segue {
namespace {

SkeletonTrack makeTrack(int frames) {
  auto joints = sharedJointSet(JointSet::kinectV1());
  SkeletonTrack track("sensor", TrackRole::Sensor, joints);
  std::vector<Eigen::Vector3f> positions(20);
  std::vector<TrackingState> states(20, TrackingState::Tracked);
  std::vector<float> confidences(20, 1.0F);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < 20; ++j)
      positions[j] = Eigen::Vector3f(0.01F * j, -0.1F * f, 2.0F);
    track.appendFrame(f / 30.0, positions, states, confidences);
  }
  return track;
}

TEST(SkeletonTrack, StoresFrameMajorSamples) {
  const SkeletonTrack track = makeTrack(3);
  EXPECT_EQ(track.frameCount(), 3);
  EXPECT_EQ(track.jointCount(), 20);
  EXPECT_FLOAT_EQ(track.position(2, 5).x(), 0.05F);
  EXPECT_FLOAT_EQ(track.position(2, 5).y(), -0.2F);
  EXPECT_EQ(track.positions(1).size(), 20U);
  EXPECT_TRUE(track.validate().isOk());
}

TEST(SkeletonTrack, ValidateRejectsNonIncreasingTimestamps) {
  SkeletonTrack track = makeTrack(4);
  track.timestamps()[2] = track.timestamps()[1];
  const Status status = track.validate();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().frame, 2);
}

TEST(SkeletonTrack, ValidateRejectsNaNOnlyWhereJointIsPresent) {
  SkeletonTrack track = makeTrack(2);
  track.position(1, 3).x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(track.validate().where().field, "joint Head");
  track.states(1)[3] = TrackingState::NotTracked;
  EXPECT_TRUE(track.validate().isOk()) << "an untracked joint may hold anything";
}

TEST(SkeletonTrack, ValidateRejectsConfidenceOutsideUnitRange) {
  SkeletonTrack track = makeTrack(2);
  track.confidences(0)[0] = 1.5F;
  EXPECT_EQ(track.validate().code(), StatusCode::Malformed);
}

TEST(SkeletonTrack, StatisticsCountStates) {
  SkeletonTrack track = makeTrack(5);
  track.states(0)[1] = TrackingState::Inferred;
  track.states(3)[2] = TrackingState::NotTracked;
  const auto stats = track.statistics();
  EXPECT_EQ(stats.frames, 5);
  EXPECT_EQ(stats.tracked, 98);
  EXPECT_EQ(stats.inferred, 1);
  EXPECT_EQ(stats.notTracked, 1);
  EXPECT_EQ(stats.framesFullyTracked, 3);
  EXPECT_NEAR(stats.trackedFraction(), 0.98, 1e-12);
}

TEST(SkeletonTrack, ZerosHasRegularTimestamps) {
  const auto track = SkeletonTrack::zeros("truth", TrackRole::GroundTruth,
                                          sharedJointSet(JointSet::openNI()), 10, 25.0);
  EXPECT_EQ(track.frameCount(), 10);
  EXPECT_DOUBLE_EQ(track.timestamp(5), 0.2);
  EXPECT_EQ(trackRoleFromString("truth"), TrackRole::GroundTruth);
}

// MSRC-12 sequences start with frames of no skeleton at all: views open on the first that has one.
TEST(SkeletonTrack, FindsTheNextFrameWithASkeleton) {
  SkeletonTrack track = makeTrack(6);
  for (int f : {0, 1, 2, 5}) {
    for (TrackingState& state : track.states(f))
      state = TrackingState::NotTracked;
  }
  track.states(4)[3] = TrackingState::NotTracked;  // one joint missing still shows a skeleton
  EXPECT_FALSE(track.hasSkeleton(0));
  EXPECT_TRUE(track.hasSkeleton(4));
  EXPECT_EQ(track.nextFrameWithSkeleton(), 3);
  EXPECT_EQ(track.nextFrameWithSkeleton(4), 4);
  EXPECT_EQ(track.nextFrameWithSkeleton(5), 3);  // wraps round to the start
  for (TrackingState& state : track.states(3))
    state = TrackingState::NotTracked;
  for (TrackingState& state : track.states(4))
    state = TrackingState::NotTracked;
  EXPECT_EQ(track.nextFrameWithSkeleton(), -1);
}

}  // namespace
}  // namespace segue
