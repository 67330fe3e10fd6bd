#include "segue/analysis/FitAccuracy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace segue {
namespace {

// A two-joint chain: root at the origin, child at (0, 1, 0). Built on a real joint set by
// leaving the other joints untracked.
SkeletonTrack twoJointTrack(const std::vector<Eigen::Vector3f>& pair,
                            TrackingState childState = TrackingState::Tracked) {
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  std::vector<Eigen::Vector3f> positions(20, Eigen::Vector3f(9, 9, 9));
  std::vector<TrackingState> states(20, TrackingState::NotTracked);
  std::vector<float> confidences(20, 0.0F);
  positions[0] = pair[0];  // HipCenter
  positions[1] = pair[1];  // Spine, child of HipCenter
  states[0] = TrackingState::Tracked;
  states[1] = childState;
  track.appendFrame(0.0, positions, states, confidences);
  return track;
}

TEST(FitAccuracy, NearestJointAndNearestBoneMatchHandComputedValues) {
  const auto track = twoJointTrack({{0, 0, 0}, {0, 1, 0}});
  const auto skeleton =
      SkeletonGeometry::fromFrame(track.jointSet(), track.positions(0), track.states(0));
  EXPECT_EQ(skeleton.jointCount(), 2);
  EXPECT_EQ(skeleton.boneCount(), 1);
  // (1,0,0): joints at 1 and sqrt(2), bone at 1. (0,2,0): joints at 2 and 1, bone at 1.
  // (0.5,0.5,0): joints at sqrt(0.5) each, bone at 0.5.
  const PointSet points =
      PointSet::fromPoints(std::vector<Eigen::Vector3f>{{1, 0, 0}, {0, 2, 0}, {0.5F, 0.5F, 0}});
  EXPECT_NEAR(fitDistance(points.view(), skeleton, FitMeasure::NearestJoint),
              (1.0 + 1.0 + std::sqrt(0.5)) / 3.0, 1e-6);
  EXPECT_NEAR(fitDistance(points.view(), skeleton, FitMeasure::NearestBone),
              (1.0 + 1.0 + 0.5) / 3.0, 1e-6);
}

TEST(FitAccuracy, ManyPointsAcrossBlocksSumExactly) {
  // 130 points (two full blocks and a tail) all 0.25 m from the only joint.
  std::vector<Eigen::Vector3f> raw;
  for (int i = 0; i < 130; ++i) {
    const double a = 0.1 * i;
    raw.emplace_back(static_cast<float>(0.25 * std::cos(a)), static_cast<float>(0.25 * std::sin(a)),
                     0.0F);
  }
  const auto track = twoJointTrack({{0, 0, 0}, {5, 5, 5}}, TrackingState::NotTracked);
  const auto skeleton =
      SkeletonGeometry::fromFrame(track.jointSet(), track.positions(0), track.states(0));
  EXPECT_EQ(skeleton.jointCount(), 1);
  EXPECT_EQ(skeleton.boneCount(), 0);
  const PointSet points = PointSet::fromPoints(raw);
  EXPECT_NEAR(fitDistanceSum(points.view(), skeleton, FitMeasure::NearestJoint), 130 * 0.25, 1e-4);
  // Abandoning stops past the bound and returns a partial sum already above it.
  const double partial = fitDistanceSum(points.view(), skeleton, FitMeasure::NearestJoint, 10.0);
  EXPECT_GT(partial, 10.0);
  EXPECT_LT(partial, 130 * 0.25);
  // No bone: the bone measure is undefined, not zero.
  EXPECT_TRUE(std::isnan(fitDistance(points.view(), skeleton, FitMeasure::NearestBone)));
}

TEST(FitAccuracy, UntrackedAndNaNJointsAreLeftOut) {
  auto track = twoJointTrack({{0, 0, 0}, {0, 1, 0}});
  track.position(0, 1) = Eigen::Vector3f(NAN, 0, 0);
  const auto skeleton =
      SkeletonGeometry::fromFrame(track.jointSet(), track.positions(0), track.states(0));
  EXPECT_EQ(skeleton.jointCount(), 1);
  const PointSet points = PointSet::fromPoints(std::vector<Eigen::Vector3f>{{0, 2, 0}});
  EXPECT_NEAR(fitDistance(points.view(), skeleton, FitMeasure::NearestJoint), 2.0, 1e-6);
}

TEST(FitAccuracy, FitTrackReportsWhyAFrameHasNoFit) {
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  const std::vector<Eigen::Vector3f> positions(20, Eigen::Vector3f(0, 0, 2));
  const std::vector<float> confidences(20, 1.0F);
  track.appendFrame(0.0, positions, std::vector<TrackingState>(20, TrackingState::Tracked),
                    confidences);
  track.appendFrame(0.1, positions, std::vector<TrackingState>(20, TrackingState::NotTracked),
                    confidences);
  track.appendFrame(0.2, positions, std::vector<TrackingState>(20, TrackingState::Tracked),
                    confidences);
  const PointSet near = PointSet::fromPoints(std::vector<Eigen::Vector3f>{{0, 0, 2.05F}});
  const PointSet empty;
  const std::vector<PointSetView> clouds{near.view(), near.view(), empty.view()};
  auto fits = fitTrack(track, clouds, FitOptions{});
  ASSERT_TRUE(fits.isOk()) << fits.status().describe();
  EXPECT_EQ((*fits)[0].problem, FitProblem::None);
  EXPECT_NEAR((*fits)[0].distance, 0.05, 1e-6);
  EXPECT_TRUE((*fits)[0].passes(0.1));
  EXPECT_EQ((*fits)[1].problem, FitProblem::NoUsableJoints);
  EXPECT_TRUE(std::isnan((*fits)[1].distance));
  EXPECT_FALSE((*fits)[1].passes(0.1));
  EXPECT_EQ((*fits)[2].problem, FitProblem::NoPoints);

  const std::vector<PointSetView> tooFew{near.view()};
  auto mismatch = fitTrack(track, tooFew, FitOptions{});
  ASSERT_FALSE(mismatch.isOk());
  EXPECT_NE(mismatch.status().message().find("3 frames but 1 point sets"), std::string::npos);
  EXPECT_FALSE(fitTrack(track, clouds, FitOptions{.thresholdMetres = -1}).isOk());
}

}  // namespace
}  // namespace segue

namespace segue {
namespace {

// A capture whose good frames all sit a few centimetres off (fits near 0.104 m) and whose bad
// frames stand out: the suggestion passes the first and fails the second, where the paper's
// 0.1 m would fail nearly everything.
TEST(FitDistribution, TheSuggestedThresholdSeparatesOutstandingFitsFromTheTypicalOnes) {
  std::vector<double> fits;
  for (int k = 0; k < 90; ++k)
    fits.push_back(0.104 + 0.004 * std::sin(0.7 * k));
  for (int k = 0; k < 10; ++k)
    fits.push_back(0.2 + 0.01 * k);
  fits.push_back(std::numeric_limits<double>::quiet_NaN());  // a frame without points
  fits.push_back(std::numeric_limits<double>::infinity());
  const FitDistribution distribution = describeFits(fits);
  EXPECT_EQ(distribution.frames(), 100);
  EXPECT_NEAR(distribution.median, 0.104, 0.003);
  EXPECT_GT(distribution.suggestedThreshold, 0.108);  // above every good frame
  EXPECT_LT(distribution.suggestedThreshold, 0.2);    // below every bad one
  EXPECT_NEAR(distribution.shareAbove(distribution.suggestedThreshold), 0.10, 1e-12);
  EXPECT_GT(distribution.shareAbove(0.1), 0.5);
  EXPECT_DOUBLE_EQ(distribution.shareAbove(1.0), 0.0);
  EXPECT_TRUE(std::is_sorted(distribution.sortedFits.begin(), distribution.sortedFits.end()));
}

TEST(FitDistribution, NoFitsSuggestNothing) {
  const std::vector<double> none = {std::numeric_limits<double>::quiet_NaN()};
  const FitDistribution distribution = describeFits(none);
  EXPECT_EQ(distribution.frames(), 0);
  EXPECT_TRUE(std::isnan(distribution.suggestedThreshold));
  EXPECT_DOUBLE_EQ(distribution.shareAbove(0.1), 0.0);
}

}  // namespace
}  // namespace segue

namespace segue {
namespace {

// The per-joint shares add up to the frame's fit, and a joint placed away from its points shows:
// its points go to the joints beside it, which then carry the error.
TEST(FitByJoint, TheSharesAddUpToTheFitAndTheMisplacedJointStandsOut) {
  const JointSet& set = JointSet::kinectV1();
  std::vector<Eigen::Vector3f> joints(static_cast<std::size_t>(set.size()));
  for (int j = 0; j < set.size(); ++j)
    joints[static_cast<std::size_t>(j)] = {0.1F * j, 0, 2};
  std::vector<TrackingState> states(joints.size(), TrackingState::Tracked);
  std::vector<Eigen::Vector3f> cloud;
  for (int j = 0; j < set.size(); ++j) {  // a few points 1 cm from every joint
    for (int k = 0; k < 5; ++k)
      cloud.push_back(joints[static_cast<std::size_t>(j)] + Eigen::Vector3f(0, 0.01F, 0));
  }
  const int moved = 7;
  joints[moved] += Eigen::Vector3f(0, 0.3F, 0);  // this joint's points are now 0.29 m away
  const PointSet points = PointSet::fromPoints(cloud);
  const std::vector<JointFitShare> shares = fitByJoint(points.view(), set, joints, states);
  ASSERT_EQ(shares.size(), static_cast<std::size_t>(set.size()));
  double sum = 0.0;
  std::int64_t counted = 0;
  const JointFitShare* largest = &shares.front();
  for (const JointFitShare& share : shares) {
    sum += share.distanceSum;
    counted += share.points;
    if (share.distanceSum > largest->distanceSum) largest = &share;
  }
  EXPECT_EQ(counted, static_cast<std::int64_t>(cloud.size()));
  const SkeletonGeometry geometry = SkeletonGeometry::fromFrame(set, joints, states);
  EXPECT_NEAR(sum / static_cast<double>(cloud.size()),
              fitDistance(points.view(), geometry, FitMeasure::NearestJoint), 1e-6);
  EXPECT_TRUE(largest->joint == moved - 1 || largest->joint == moved + 1) << largest->joint;
  EXPECT_GT(largest->distanceSum, 5 * 0.05);  // its own five points and the moved joint's
  EXPECT_TRUE(fitByJoint(PointSet{}.view(), set, joints, states).front().points == 0);
  states[3] = TrackingState::NotTracked;  // a joint the fit cannot use has no share
  const std::vector<JointFitShare> without = fitByJoint(points.view(), set, joints, states);
  ASSERT_EQ(without.size(), static_cast<std::size_t>(set.size() - 1));
  for (const JointFitShare& share : without)
    EXPECT_NE(share.joint, 3);
}

}  // namespace
}  // namespace segue
