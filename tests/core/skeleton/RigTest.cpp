#include "segue/skeleton/Rig.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "RigFixtures.h"
#include "TestPaths.h"

namespace segue {
namespace {

using test::FixtureRandom;
using test::kinectLikeRig;
using test::randomPose;

std::shared_ptr<const JointSet> shared(const JointSet& set) {
  return std::shared_ptr<const JointSet>(&set, [](const JointSet*) {});
}

float maxDistance(std::span<const Eigen::Vector3f> a, std::span<const Eigen::Vector3f> b) {
  float worst = 0.0F;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, (a[i] - b[i]).norm());
  return worst;
}

// Frame-major positions of `frames` random poses of `rig`.
std::vector<Eigen::Vector3f> randomTrack(const Rig& rig, int frames, std::uint64_t seed) {
  FixtureRandom random(seed);
  std::vector<Eigen::Vector3f> all;
  for (int f = 0; f < frames; ++f) {
    const auto positions = rig.toPositions(randomPose(random, rig.jointCount(), 1.0F));
    all.insert(all.end(), positions.begin(), positions.end());
  }
  return all;
}

class RigRoundTrip : public ::testing::TestWithParam<const JointSet*> {};

TEST_P(RigRoundTrip, PositionsComeBackWithin1e4Metres) {
  const Rig rig = kinectLikeRig(*GetParam());
  FixtureRandom random(7);
  float worst = 0.0F;
  for (int trial = 0; trial < 200; ++trial) {
    const auto positions = rig.toPositions(randomPose(random, rig.jointCount(), 1.5F));
    const LocalPose pose = rig.toLocalPose(positions);
    const auto back = rig.toPositions(pose);
    worst = std::max(worst, maxDistance(positions, back));
  }
  EXPECT_LT(worst, 1e-4F);
}

TEST_P(RigRoundTrip, EstimatedRigReproducesItsTrack) {
  // A track whose bones have fixed lengths: the estimated rig finds the lengths and reproduces
  // every frame.
  const Rig truth = kinectLikeRig(*GetParam());
  const auto track = randomTrack(truth, 60, 11);
  auto estimated = Rig::estimate(shared(*GetParam()), track, {});
  ASSERT_TRUE(estimated.isOk()) << estimated.status().describe();
  for (int j = 1; j < truth.jointCount(); ++j) {
    EXPECT_NEAR(estimated->boneLength(j), truth.boneLength(j), 1e-5) << GetParam()->joint(j).name;
  }
  const int n = truth.jointCount();
  float worst = 0.0F;
  for (int f = 0; f < 60; ++f) {
    const std::span<const Eigen::Vector3f> frame(track.data() + static_cast<std::size_t>(f * n),
                                                 static_cast<std::size_t>(n));
    const auto back = estimated->toPositions(estimated->toLocalPose(frame));
    worst = std::max(worst, maxDistance(frame, back));
  }
  EXPECT_LT(worst, 1e-4F);
}

INSTANTIATE_TEST_SUITE_P(BuiltInSets, RigRoundTrip,
                         ::testing::Values(&JointSet::kinectV1(), &JointSet::kinectV2(),
                                           &JointSet::openNI()),
                         [](const auto& param) { return param.param->name(); });

TEST(Rig, ForwardKinematicsKeepsBoneLengthsExactly) {
  const Rig rig = kinectLikeRig(JointSet::kinectV2());
  FixtureRandom random(3);
  for (int trial = 0; trial < 100; ++trial) {
    const auto positions = rig.toPositions(randomPose(random, rig.jointCount(), 3.0F));
    EXPECT_LT(rig.maxBoneLengthError(positions), 1e-5F);
  }
}

TEST(Rig, RestPoseIsACanonicalTPoseFacingTheCamera) {
  const Rig truth = kinectLikeRig(JointSet::kinectV1());
  // Estimate from posed data: the rest pose must not depend on the poses seen.
  auto rig = Rig::estimate(shared(JointSet::kinectV1()), randomTrack(truth, 40, 5), {});
  ASSERT_TRUE(rig.isOk());
  const JointSet& set = JointSet::kinectV1();
  auto direction = [&](const char* name) {
    return rig->restOffset(*set.indexOf(name)).normalized().eval();
  };
  EXPECT_LT((direction("Spine") - Eigen::Vector3f(0, -1, 0)).norm(), 1e-5F);  // up = -y
  EXPECT_LT((direction("ElbowLeft") - Eigen::Vector3f(1, 0, 0)).norm(), 1e-5F);
  EXPECT_LT((direction("ElbowRight") - Eigen::Vector3f(-1, 0, 0)).norm(), 1e-5F);
  EXPECT_LT((direction("KneeLeft") - Eigen::Vector3f(0, 1, 0)).norm(), 1e-5F);
  EXPECT_LT((direction("FootLeft") - Eigen::Vector3f(0, 0, -1)).norm(), 1e-5F);
  // The hips keep their arrangement relative to the pelvis frame: below the hip centre, and
  // the left one on the person's left (+x).
  const Eigen::Vector3f hipLeft = rig->restOffset(*set.indexOf("HipLeft"));
  const Eigen::Vector3f expected = truth.restOffset(*set.indexOf("HipLeft"));
  EXPECT_LT((hipLeft - expected).norm(), 1e-4F);
  EXPECT_GT(hipLeft.x(), 0.0F);
  EXPECT_GT(hipLeft.y(), 0.0F);
}

TEST(Rig, MedianLengthIgnoresOutlierFrames) {
  const Rig truth = kinectLikeRig(JointSet::kinectV1());
  auto track = randomTrack(truth, 51, 9);
  const int n = truth.jointCount();
  const int hand = *JointSet::kinectV1().indexOf("HandRight");
  // A fifth of the frames throw the hand 40 cm away.
  for (int f = 0; f < 51; f += 5)
    track[static_cast<std::size_t>(f * n + hand)] += Eigen::Vector3f(0.4F, 0, 0);
  auto rig = Rig::estimate(shared(JointSet::kinectV1()), track, {});
  ASSERT_TRUE(rig.isOk());
  EXPECT_NEAR(rig->boneLength(hand), truth.boneLength(hand), 1e-5);
}

TEST(Rig, MaskedSamplesDoNotCount) {
  const Rig truth = kinectLikeRig(JointSet::kinectV1());
  auto track = randomTrack(truth, 20, 13);
  const int n = truth.jointCount();
  const int head = *JointSet::kinectV1().indexOf("Head");
  std::vector<std::uint8_t> usable(track.size(), 1);
  for (int f = 0; f < 20; f += 2) {
    track[static_cast<std::size_t>(f * n + head)] = Eigen::Vector3f::Constant(NAN);
    usable[static_cast<std::size_t>(f * n + head)] = 0;
  }
  auto rig = Rig::estimate(shared(JointSet::kinectV1()), track, usable);
  ASSERT_TRUE(rig.isOk()) << rig.status().describe();
  EXPECT_NEAR(rig->boneLength(head), truth.boneLength(head), 1e-5);
}

// Tracked samples (2) set the lengths; inferred ones (1) count only for a bone with too few
// tracked ones, as MSR Action3D's spine, inferred in nearly every frame.
TEST(Rig, InferredSamplesServeOnlyBonesWithoutTrackedOnes) {
  const Rig truth = kinectLikeRig(JointSet::kinectV1());
  auto track = randomTrack(truth, 30, 17);
  const int n = truth.jointCount();
  const int spine = *JointSet::kinectV1().indexOf("Spine");
  const int hand = *JointSet::kinectV1().indexOf("HandRight");
  std::vector<std::uint8_t> usable(track.size(), Rig::kPreferredSample);
  for (int f = 0; f < 30; ++f) {
    usable[static_cast<std::size_t>(f * n + spine)] = Rig::kFallbackSample;
    // Inferred hands, two thirds of the frames and 30 cm off: tracked ones decide this bone.
    if (f % 3 != 0) {
      usable[static_cast<std::size_t>(f * n + hand)] = Rig::kFallbackSample;
      track[static_cast<std::size_t>(f * n + hand)] += Eigen::Vector3f(0.3F, 0, 0);
    }
  }
  auto rig = Rig::estimate(shared(JointSet::kinectV1()), track, usable);
  ASSERT_TRUE(rig.isOk()) << rig.status().describe();
  EXPECT_NEAR(rig->boneLength(spine), truth.boneLength(spine), 1e-5);
  EXPECT_NEAR(rig->boneLength(hand), truth.boneLength(hand), 1e-5);
}

TEST(Rig, SwingJointsAddNoTwistToTheirParent) {
  // The twist cue of a single-child joint is its parent's frame: a pose in which only the elbow
  // bone turns gives the shoulder a pure swing (its rotation axis is perpendicular to the bone).
  const Rig rig = kinectLikeRig(JointSet::kinectV1());
  const int shoulder = *JointSet::kinectV1().indexOf("ShoulderLeft");
  LocalPose pose = LocalPose::identity(rig.jointCount());
  // A swing of 0.7 rad about z after a twist of 0.5 rad about the bone (+x): the twist does not
  // move any joint, so it cannot be recovered; the rig reports the swing alone.
  pose.localRotations[static_cast<std::size_t>(shoulder)] =
      Eigen::Quaternionf(Eigen::AngleAxisf(0.7F, Eigen::Vector3f(0, 0, 1))) *
      Eigen::Quaternionf(Eigen::AngleAxisf(0.5F, Eigen::Vector3f(1, 0, 0)));
  const LocalPose solved = rig.toLocalPose(rig.toPositions(pose));
  const Eigen::AngleAxisf swing(solved.localRotations[static_cast<std::size_t>(shoulder)]);
  EXPECT_NEAR(swing.angle(), 0.7F, 1e-4);
  EXPECT_NEAR(std::abs(swing.axis().dot(rig.restOffset(shoulder + 1).normalized())), 0.0F, 1e-4);
}

TEST(Rig, RejectsBadInput) {
  auto set = shared(JointSet::kinectV1());
  EXPECT_EQ(Rig::create(set, std::vector<Eigen::Vector3f>(3)).status().code(),
            StatusCode::InvalidArgument);
  std::vector<Eigen::Vector3f> offsets(20, Eigen::Vector3f(0, -0.1F, 0));
  offsets[5] = Eigen::Vector3f(NAN, 0, 0);
  const auto nanOffset = Rig::create(set, offsets);
  ASSERT_FALSE(nanOffset.isOk());
  EXPECT_NE(nanOffset.status().describe().find("ElbowLeft"), std::string::npos);

  std::vector<Eigen::Vector3f> partial(25, Eigen::Vector3f::Zero());  // not whole frames
  EXPECT_FALSE(Rig::estimate(set, partial, {}).isOk());
  std::vector<Eigen::Vector3f> frame(20, Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> shortMask(3, 1);
  EXPECT_FALSE(Rig::estimate(set, frame, shortMask).isOk());

  // A joint that is never usable: the error names the bone.
  const Rig truth = kinectLikeRig(JointSet::kinectV1());
  const auto track = randomTrack(truth, 4, 1);
  std::vector<std::uint8_t> mask(track.size(), 1);
  for (int f = 0; f < 4; ++f)
    mask[static_cast<std::size_t>(f * 20 + 7)] = 0;  // HandLeft
  const auto never = Rig::estimate(set, track, mask);
  ASSERT_FALSE(never.isOk());
  EXPECT_NE(never.status().describe().find("HandLeft"), std::string::npos);
}

// MSRC-12 frames (Kinect v1 skeleton space: +x sensor's left, +y up) in the optical frame.
std::vector<Eigen::Vector3f> readMsrcPositions(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<Eigen::Vector3f> all;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double t = 0;
    fields >> t;
    std::vector<Eigen::Vector3f> frame;
    bool skeleton = true;
    for (int j = 0; j < 20; ++j) {
      float x = 0, y = 0, z = 0, w = 0;
      fields >> x >> y >> z >> w;
      skeleton = skeleton && w == 1.0F;
      frame.emplace_back(-x, -y, z);
    }
    if (fields && skeleton) all.insert(all.end(), frame.begin(), frame.end());
  }
  return all;
}

TEST(Rig, RealKinectCaptureKeepsShapeAndGainsExactBones) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12/P2_2_1_p05.csv", file);
  const auto track = readMsrcPositions(file);
  ASSERT_GT(track.size(), 20U * 500U);
  auto rig = Rig::estimate(shared(JointSet::kinectV1()), track, {});
  ASSERT_TRUE(rig.isOk()) << rig.status().describe();
  const JointSet& set = JointSet::kinectV1();
  // An adult's upper arm and thigh, as a Kinect v1 sees them.
  EXPECT_GT(rig->boneLength(*set.indexOf("ElbowLeft")), 0.18F);
  EXPECT_LT(rig->boneLength(*set.indexOf("ElbowLeft")), 0.40F);
  EXPECT_GT(rig->boneLength(*set.indexOf("KneeLeft")), 0.30F);
  EXPECT_LT(rig->boneLength(*set.indexOf("KneeLeft")), 0.60F);

  // Sensor bones stretch from frame to frame; through the rig every bone has its rest length,
  // and the joints stay close to where the sensor put them.
  const std::size_t frames = track.size() / 20;
  std::vector<float> errors;
  for (std::size_t f = 0; f < frames; ++f) {
    const std::span<const Eigen::Vector3f> frame(track.data() + f * 20, 20);
    const auto back = rig->toPositions(rig->toLocalPose(frame));
    EXPECT_LT(rig->maxBoneLengthError(back), 1e-5F);
    for (int j = 0; j < 20; ++j) {
      errors.push_back(
          (back[static_cast<std::size_t>(j)] - frame[static_cast<std::size_t>(j)]).norm());
    }
  }
  std::sort(errors.begin(), errors.end());
  const float median = errors[errors.size() / 2];
  const float p95 = errors[errors.size() * 95 / 100];
  std::cout << "MSRC-12 P2_2_1_p05 through the rig: median joint offset " << median
            << " m, 95th percentile " << p95 << " m\n";
  EXPECT_LT(median, 0.03F);
  EXPECT_LT(p95, 0.10F);
}

}  // namespace
}  // namespace segue
