// Binding points to bones and posing them: exact rigid motions, the blend at a joint, the
// dual-quaternion blend against the linear one's collapse, a stretched bone, dropped
// background, and the cache.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "TestPaths.h"
#include "segue/skinning/CloudBinding.h"
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/synth/BodyKinematics.h"

namespace segue {
namespace {

// The synthetic body standing, in the camera frame 2.5 m in front of the camera.
std::vector<Eigen::Vector3f> standingJoints(const BodyModel& body, const PoseAngles& angles) {
  BodyPose pose;
  poseBody(body, angles, pose);
  std::vector<Eigen::Vector3f> joints;
  for (const Eigen::Vector3d& j : pose.joints) {
    // Stage (x left, y up, z toward the camera) to optical (x right, y down, z forward).
    joints.emplace_back(static_cast<float>(-j.x()), static_cast<float>(1.0 - j.y()),
                        static_cast<float>(2.5 - j.z()));
  }
  return joints;
}

SkeletonTrack trackOf(const std::vector<std::vector<Eigen::Vector3f>>& frames) {
  SkeletonTrack track("test", TrackRole::GroundTruth, sharedJointSet(JointSet::kinectV1()));
  const std::vector<TrackingState> states(20, TrackingState::Tracked);
  const std::vector<float> confidences(20, 1.0F);
  for (std::size_t f = 0; f < frames.size(); ++f)
    track.appendFrame(static_cast<double>(f) / 30.0, frames[f], states, confidences);
  return track;
}

PersonCloudSequence sequenceOf(const std::vector<std::vector<Eigen::Vector3f>>& clouds) {
  PersonCloudSequence sequence;
  for (const auto& c : clouds)
    sequence.append(c, FrameSegmentation::Ok);
  sequence.setKey("test-clouds");
  return sequence;
}

struct BodyFixture {
  BodyModel body = BodyModel::create({}).value();
  Intrinsics intrinsics{
      .width = 320, .height = 240, .fx = 262.5, .fy = 262.5, .cx = 159.5, .cy = 119.5};
  SyntheticBodyClouds clouds{body, intrinsics, 0.02};
};

TEST(CloudBindingTest, ARigidMotionOfTheWholeBodyMovesEveryPointExactly) {
  BodyFixture fixture;
  const auto joints = standingJoints(fixture.body, restPose(fixture.body));
  const auto cloud = fixture.clouds.truthAt(joints).value().cloud;
  ASSERT_GT(cloud.size(), 500U);
  const Eigen::Quaternionf turn(
      Eigen::AngleAxisf(0.7F, Eigen::Vector3f(0.2F, 1.0F, 0.1F).normalized()));
  const Eigen::Vector3f shift(0.3F, -0.1F, 0.4F);
  std::vector<Eigen::Vector3f> moved;
  for (const auto& j : joints)
    moved.push_back(turn * j + shift);
  const auto clouds = sequenceOf({cloud});
  const auto binding = bindCloudSequence(clouds, trackOf({joints}), {}).value();
  ASSERT_EQ(binding.status(0), FrameBinding::Bound);
  EXPECT_EQ(binding.droppedPoints(0), 0);
  // A rigid motion changes no bone's length, so stretching bones changes nothing either.
  for (const bool stretchBones : {false, true}) {
    std::vector<BoneMotion> motions;
    boneMotions(JointSet::kinectV1(), joints, moved, motions, stretchBones);
    for (const SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
      std::vector<Eigen::Vector3f> posed;
      skinPoints(clouds.xs(0), clouds.ys(0), clouds.zs(0), binding.influences(0), motions, method,
                 posed);
      ASSERT_EQ(posed.size(), cloud.size());
      double worst = 0.0;
      for (std::size_t i = 0; i < cloud.size(); ++i)
        worst = std::max(worst, static_cast<double>((posed[i] - (turn * cloud[i] + shift)).norm()));
      EXPECT_LT(worst, 1e-4) << toString(method) << (stretchBones ? ", stretching" : "");
    }
  }
}

TEST(CloudBindingTest, PointsNearAJointTakeBothBonesAndWeightsSumToOne) {
  BodyFixture fixture;
  const auto joints = standingJoints(fixture.body, restPose(fixture.body));
  const auto cloud = fixture.clouds.truthAt(joints).value().cloud;
  const auto clouds = sequenceOf({cloud});
  const auto binding = bindCloudSequence(clouds, trackOf({joints}), {}).value();
  const auto bones = JointSet::kinectV1().bones();
  const Eigen::Vector3f elbow = joints[SynthJoint::ElbowLeft];
  int nearElbow = 0, blended = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const PointInfluence& influence = binding.influences(0)[i];
    int sum = 0;
    for (int n = 0; n < kMaxBoneInfluences; ++n)
      sum += influence.weights[static_cast<std::size_t>(n)];
    ASSERT_EQ(sum, 65535);
    if ((cloud[i] - elbow).norm() > 0.05F) continue;
    ++nearElbow;
    float upper = 0.0F, fore = 0.0F;
    for (int n = 0; n < kMaxBoneInfluences; ++n) {
      const auto bone = bones[influence.bones[static_cast<std::size_t>(n)]];
      if (bone.first == SynthJoint::ElbowLeft) upper += influence.weight(n);
      if (bone.first == SynthJoint::WristLeft) fore += influence.weight(n);
    }
    if (upper > 0.2F && fore > 0.2F) ++blended;
  }
  ASSERT_GT(nearElbow, 3);
  EXPECT_GT(blended, nearElbow / 2);
}

TEST(CloudBindingTest, DualQuaternionsKeepTheVolumeThatLinearBlendingLoses) {
  // One point half on each of two bones rotated +-80 degrees about the bones' common axis (a
  // twisted wrist): linear blending pulls it toward the axis, dual quaternions keep its radius.
  const std::vector<BoneMotion> motions = {
      {Eigen::Quaternionf(Eigen::AngleAxisf(1.4F, Eigen::Vector3f::UnitX())),
       Eigen::Vector3f::Zero()},
      {Eigen::Quaternionf(Eigen::AngleAxisf(-1.4F, Eigen::Vector3f::UnitX())),
       Eigen::Vector3f::Zero()}};
  PointInfluence influence;
  influence.bones = {0, 1, 0, 0};
  influence.weights = {32768, 32767, 0, 0};
  const std::vector<float> x{0.0F}, y{0.05F}, z{0.0F};
  std::vector<Eigen::Vector3f> linear, dual;
  skinPoints(x, y, z, std::span(&influence, 1), motions, SkinningMethod::Linear, linear);
  skinPoints(x, y, z, std::span(&influence, 1), motions, SkinningMethod::DualQuaternion, dual);
  EXPECT_NEAR(linear[0].norm(), 0.05 * std::cos(1.4), 1e-4);
  EXPECT_NEAR(dual[0].norm(), 0.05, 1e-5);
}

TEST(CloudBindingTest, BendingAnArmFollowsTheTrueSurface) {
  BodyFixture fixture;
  PoseAngles from = restPose(fixture.body);
  PoseAngles to = from;
  to.left.flexion = 0.6;
  to.left.elbow = 0.9;
  to.right.abduction = 0.5;
  to.spineTwist = 0.15;
  const auto fromJoints = standingJoints(fixture.body, from);
  const auto toJoints = standingJoints(fixture.body, to);
  const auto fromCloud = fixture.clouds.truthAt(fromJoints).value().cloud;
  const auto toCloud = fixture.clouds.truthAt(toJoints).value().cloud;
  const auto clouds = sequenceOf({fromCloud});
  const auto binding = bindCloudSequence(clouds, trackOf({fromJoints}), {}).value();
  std::vector<BoneMotion> motions;
  boneMotions(JointSet::kinectV1(), fromJoints, toJoints, motions);
  const double unposed = chamferDistance(fromCloud, toCloud)->mean;
  for (const SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    std::vector<Eigen::Vector3f> posed;
    skinPoints(clouds.xs(0), clouds.ys(0), clouds.zs(0), binding.influences(0), motions, method,
               posed);
    const double error = chamferDistance(posed, toCloud)->mean;
    // What a camera sees differs between the poses (the forearm hides other flesh), so not
    // zero; the voxel leaf is 2 cm.
    EXPECT_LT(error, 0.012) << toString(method);
    EXPECT_LT(error, 0.5 * unposed) << toString(method);
  }
}

TEST(CloudBindingTest, AStretchedBoneTakesItsFleshToBothNewEnds) {
  // The left forearm lengthened by 10 % (the wrist and the hand move along it, the hand's own
  // length unchanged). On the synthetic body a point of the forearm's flesh at a share u of the
  // way from the elbow moves u times the change along the arm, and the hand all of it.
  BodyFixture fixture;
  const SyntheticBodyClouds fullResolution(fixture.body, fixture.intrinsics, 0.0);
  const auto from = standingJoints(fixture.body, restPose(fixture.body));
  const Eigen::Vector3f elbow = from[SynthJoint::ElbowLeft], wrist = from[SynthJoint::WristLeft];
  const Eigen::Vector3f change = 0.1F * (wrist - elbow);
  auto to = from;
  to[SynthJoint::WristLeft] += change;
  to[SynthJoint::HandLeft] += change;
  const TruthAt truth = fullResolution.truthAt(from).value();
  const auto clouds = sequenceOf({truth.cloud});
  const auto binding = bindCloudSequence(clouds, trackOf({from}), {}).value();
  // Where each point near the wrist belongs on the lengthened arm, by the primitive it lies on.
  std::vector<std::size_t> nearWrist;
  std::vector<Eigen::Vector3f> expected;
  for (std::size_t i = 0; i < truth.cloud.size(); ++i) {
    const Eigen::Vector3f& p = truth.cloud[i];
    if ((p - wrist).norm() > 0.08F) continue;
    const BodyPrimitive* on = &truth.body.front();
    for (const BodyPrimitive& primitive : truth.body) {
      if (std::abs(primitive.signedDistance(p.cast<double>())) <
          std::abs(on->signedDistance(p.cast<double>())))
        on = &primitive;
    }
    float share = 0.0F;
    if (on->part == BodyPart::ForearmLeft) {
      share =
          std::clamp((p - elbow).dot(wrist - elbow) / (wrist - elbow).squaredNorm(), 0.0F, 1.0F);
    } else if (on->part == BodyPart::HandLeft) {
      share = 1.0F;
    } else {
      continue;
    }
    nearWrist.push_back(i);
    expected.push_back(p + share * change);
  }
  ASSERT_GT(nearWrist.size(), 30U);
  const double lengthChange = change.norm();
  for (const SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    struct Miss {
      double mean = 0.0, worst = 0.0;
    };
    const auto miss = [&](bool stretchBones) {
      std::vector<BoneMotion> motions;
      boneMotions(JointSet::kinectV1(), from, to, motions, stretchBones);
      std::vector<Eigen::Vector3f> posed;
      skinPoints(clouds.xs(0), clouds.ys(0), clouds.zs(0), binding.influences(0), motions, method,
                 posed);
      Miss out;
      for (std::size_t k = 0; k < nearWrist.size(); ++k) {
        const double d = (posed[nearWrist[k]] - expected[k]).norm();
        out.mean += d / static_cast<double>(nearWrist.size());
        out.worst = std::max(out.worst, d);
      }
      return out;
    };
    const Miss rigid = miss(false), stretched = miss(true);
    // Rigid, the forearm's midpoint lands on the new midpoint and its wrist end falls short by
    // up to half the change (less where the hand bone, moved in full, shares the point).
    EXPECT_GT(rigid.mean, 0.12 * lengthChange) << toString(method);
    EXPECT_GT(rigid.worst, 0.2 * lengthChange) << toString(method);
    // Stretched, only the blend with the hand bone near the wrist is left (2 % of 2.6 cm).
    EXPECT_LT(stretched.mean, 0.04 * lengthChange) << toString(method);
    EXPECT_LT(stretched.worst, 0.1 * lengthChange) << toString(method);
  }
}

TEST(CloudBindingTest, BackgroundFarFromEveryBoneIsDroppedAndCounted) {
  BodyFixture fixture;
  const auto joints = standingJoints(fixture.body, restPose(fixture.body));
  auto cloud = fixture.clouds.truthAt(joints).value().cloud;
  const std::size_t body = cloud.size();
  for (int i = 0; i < 40; ++i)
    cloud.emplace_back(-1.0F + 0.05F * static_cast<float>(i), 1.0F, 3.2F);  // floor behind
  const auto clouds = sequenceOf({cloud});
  const auto binding = bindCloudSequence(clouds, trackOf({joints}), {}).value();
  EXPECT_EQ(binding.droppedPoints(0), 40);
  std::vector<BoneMotion> motions;
  boneMotions(JointSet::kinectV1(), joints, joints, motions);
  std::vector<Eigen::Vector3f> posed;
  skinPoints(clouds.xs(0), clouds.ys(0), clouds.zs(0), binding.influences(0), motions,
             SkinningMethod::DualQuaternion, posed);
  EXPECT_EQ(posed.size(), body);
}

TEST(CloudBindingTest, FramesWithoutPointsOrSkeletonSayWhy) {
  BodyFixture fixture;
  const auto joints = standingJoints(fixture.body, restPose(fixture.body));
  const auto cloud = fixture.clouds.truthAt(joints).value().cloud;
  PersonCloudSequence clouds;
  clouds.append(cloud, FrameSegmentation::Ok);
  clouds.append({}, FrameSegmentation::NoPerson);
  clouds.append(cloud, FrameSegmentation::Ok);
  clouds.append(std::vector<Eigen::Vector3f>{{5.0F, 5.0F, 9.0F}}, FrameSegmentation::Ok);
  SkeletonTrack track = trackOf({joints, joints, joints, joints});
  track.states(2)[SynthJoint::KneeLeft] = TrackingState::NotTracked;
  const auto binding = bindCloudSequence(clouds, track, {}).value();
  EXPECT_EQ(binding.status(0), FrameBinding::Bound);
  EXPECT_EQ(binding.status(1), FrameBinding::NoPoints);
  EXPECT_EQ(binding.status(2), FrameBinding::NoSkeleton);
  EXPECT_EQ(binding.status(3), FrameBinding::Unbindable);
  EXPECT_EQ(binding.boundFrames(), 1);
  EXPECT_FALSE(bindCloudSequence(clouds, trackOf({joints}), {}));  // frame counts differ
}

TEST(CloudBindingTest, TheCacheIsReusedUntilTheSkeletonOrTheOptionsChange) {
  BodyFixture fixture;
  const auto joints = standingJoints(fixture.body, restPose(fixture.body));
  const auto clouds = sequenceOf({fixture.clouds.truthAt(joints).value().cloud});
  const SkeletonTrack track = trackOf({joints});
  const test::ScratchDir dir("cloud-binding-cache");
  const std::filesystem::path file = dir / "binding.bin";
  bool fromCache = true;
  const auto made = loadOrBindCloudSequence(clouds, track, {}, file, {}, &fromCache).value();
  EXPECT_FALSE(fromCache);
  ASSERT_TRUE(std::filesystem::exists(file));
  const auto again = loadOrBindCloudSequence(clouds, track, {}, file, {}, &fromCache).value();
  EXPECT_TRUE(fromCache);
  ASSERT_EQ(again.influences(0).size(), made.influences(0).size());
  for (std::size_t i = 0; i < made.influences(0).size(); ++i) {
    EXPECT_EQ(again.influences(0)[i].bones, made.influences(0)[i].bones);
    EXPECT_EQ(again.influences(0)[i].weights, made.influences(0)[i].weights);
  }
  SkeletonTrack moved = track;
  moved.position(0, SynthJoint::HandLeft).x() += 0.01F;
  loadOrBindCloudSequence(clouds, moved, {}, file, {}, &fromCache).value();
  EXPECT_FALSE(fromCache) << "a changed skeleton binds again";
  CloudBindingOptions wider;
  wider.falloffMetres = 0.05;
  loadOrBindCloudSequence(clouds, moved, wider, file, {}, &fromCache).value();
  EXPECT_FALSE(fromCache) << "other options bind again";
  // A damaged cache is made again, never trusted.
  std::filesystem::resize_file(file, std::filesystem::file_size(file) - 7);
  EXPECT_FALSE(readCloudBinding(file));
  loadOrBindCloudSequence(clouds, moved, wider, file, {}, &fromCache).value();
  EXPECT_FALSE(fromCache);
  EXPECT_TRUE(readCloudBinding(file));
}

}  // namespace
}  // namespace segue
