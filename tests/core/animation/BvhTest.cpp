#include "segue/animation/Bvh.h"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "AnimationFixtures.h"
#include "TestPaths.h"

namespace segue {
namespace {

using test::FixtureRandom;

constexpr float kDegree = std::numbers::pi_v<float> / 180.0F;

std::vector<std::vector<Eigen::Vector3f>> rigPositions(const Rig& rig,
                                                       std::span<const LocalPose> poses) {
  std::vector<std::vector<Eigen::Vector3f>> all;
  for (const LocalPose& pose : poses)
    all.push_back(rig.toPositions(pose));
  return all;
}

float maxDistance(const std::vector<std::vector<Eigen::Vector3f>>& a,
                  const std::vector<std::vector<Eigen::Vector3f>>& b) {
  float worst = 0.0F;
  for (std::size_t f = 0; f < a.size(); ++f) {
    for (std::size_t j = 0; j < a[f].size(); ++j)
      worst = std::max(worst, (a[f][j] - b[f][j]).norm());
  }
  return worst;
}

// The numbers on the line after `keyword` for joint `joint` ("OFFSET" of "JOINT Spine").
std::vector<double> numbersAfter(const std::string& text, const std::string& joint,
                                 const std::string& keyword) {
  std::istringstream in(text.substr(text.find(joint + "\n")));
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find(keyword);
    if (at == std::string::npos) continue;
    std::istringstream numbers(line.substr(at + keyword.size()));
    std::vector<double> values;
    double v = 0;
    while (numbers >> v)
      values.push_back(v);
    return values;
  }
  return {};
}

std::vector<double> firstFrame(const std::string& text) {
  std::istringstream in(text.substr(text.find("Frame Time:")));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::istringstream numbers(line);
  std::vector<double> values;
  double v = 0;
  while (numbers >> v)
    values.push_back(v);
  return values;
}

TEST(Euler, EveryOrderRoundTrips) {
  FixtureRandom random(21);
  for (EulerOrder order : {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ, EulerOrder::YZX,
                           EulerOrder::ZXY, EulerOrder::ZYX}) {
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Quaternionf q = random.rotation(3.1F);
      const Eigen::Vector3f angles = toEuler(q, order);
      EXPECT_LE(std::abs(angles[1]), std::numbers::pi_v<float> / 2 + 1e-5F);
      EXPECT_LT(fromEuler(angles, order).angularDistance(q), 1e-4F) << toString(order);
    }
  }
  // ZXY means R = Rz Rx Ry.
  const Eigen::Vector3f angles(0.3F, -0.2F, 0.7F);
  const Eigen::Quaternionf expected =
      Eigen::Quaternionf(Eigen::AngleAxisf(0.3F, Eigen::Vector3f::UnitZ())) *
      Eigen::Quaternionf(Eigen::AngleAxisf(-0.2F, Eigen::Vector3f::UnitX())) *
      Eigen::Quaternionf(Eigen::AngleAxisf(0.7F, Eigen::Vector3f::UnitY()));
  EXPECT_LT(fromEuler(angles, EulerOrder::ZXY).angularDistance(expected), 1e-6F);
  EXPECT_LT((toEuler(expected, EulerOrder::ZXY) - angles).norm(), 1e-5F);
  EXPECT_EQ(eulerOrderFromString("ZYX"), EulerOrder::ZYX);
  EXPECT_FALSE(eulerOrderFromString("ZZX").has_value());
}

TEST(Euler, AnglesStayContinuousAcrossHalfTurns) {
  // A joint turning steadily past 180 degrees about z: the written angle keeps growing instead
  // of jumping from +180 to -180.
  Eigen::Vector3f previous = Eigen::Vector3f::Zero();
  for (float a = 0.0F; a < 6.0F; a += 0.1F) {
    const Eigen::Vector3f angles =
        toEuler(Eigen::Quaternionf(Eigen::AngleAxisf(a, Eigen::Vector3f::UnitZ())), EulerOrder::ZXY,
                previous);
    EXPECT_NEAR(angles[0], a, 1e-4);
    previous = angles;
  }
}

TEST(Bvh, AxisMappingIsAHalfTurnAboutX) {
  // Pinned: optical (x, y, z) -> BVH (x, -y, -z); person facing the camera faces +Z, up is +Y.
  auto rig = test::sharedRig(JointSet::kinectV1());
  const JointSet& set = JointSet::kinectV1();
  LocalPose pose = LocalPose::identity(rig->jointCount());
  pose.rootTranslation = Eigen::Vector3f(0.1F, -0.2F, 2.5F);
  const int elbow = *set.indexOf("ElbowLeft");
  const int knee = *set.indexOf("KneeRight");
  pose.localRotations[static_cast<std::size_t>(elbow)] =
      Eigen::Quaternionf(Eigen::AngleAxisf(30.0F * kDegree, Eigen::Vector3f::UnitY()));
  pose.localRotations[static_cast<std::size_t>(knee)] =
      Eigen::Quaternionf(Eigen::AngleAxisf(40.0F * kDegree, Eigen::Vector3f::UnitX()));
  const auto text = formatBvh(*rig, std::span<const LocalPose>(&pose, 1), 30.0);
  ASSERT_TRUE(text.isOk());
  const auto spine = numbersAfter(*text, "JOINT Spine", "OFFSET");
  ASSERT_EQ(spine.size(), 3U);
  EXPECT_NEAR(spine[1], 0.25, 1e-6);  // up the spine: +Y
  const auto elbowOffset = numbersAfter(*text, "JOINT ElbowLeft", "OFFSET");
  EXPECT_NEAR(elbowOffset[0], 0.28, 1e-6);  // the person's left: +X
  const auto foot = numbersAfter(*text, "JOINT FootLeft", "OFFSET");
  EXPECT_NEAR(foot[2], 0.12, 1e-6);  // toes toward the camera: +Z
  const auto root = numbersAfter(*text, "ROOT HipCenter", "CHANNELS");
  EXPECT_NE(text->find("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"),
            std::string::npos);
  const auto values = firstFrame(*text);
  ASSERT_EQ(values.size(), 3U + 3U * 20U);
  EXPECT_NEAR(values[0], 0.1, 1e-6);
  EXPECT_NEAR(values[1], 0.2, 1e-6);
  EXPECT_NEAR(values[2], -2.5, 1e-6);
  // Depth-first order puts ElbowLeft 6th (HipCenter Spine ShoulderCenter Head ShoulderLeft
  // ElbowLeft) and KneeRight 18th; channels Z X Y.
  const std::size_t elbowValues = 3 + 3 * 5;
  EXPECT_NEAR(values[elbowValues + 2], -30.0, 1e-4);  // about optical +y = about BVH -Y
  const std::size_t kneeValues = 3 + 3 * 17;
  EXPECT_NEAR(values[kneeValues + 1], 40.0, 1e-4);                 // about +x either way
  EXPECT_EQ(std::count(text->begin(), text->end(), '{'), 20 + 5);  // 5 leaves: End Sites
  (void)root;
}

TEST(Bvh, WriteReadRoundTripKeepsEveryJoint) {
  auto rig = test::sharedRig(JointSet::kinectV2());
  FixtureRandom random(4);
  std::vector<LocalPose> poses;
  for (int f = 0; f < 12; ++f)
    poses.push_back(test::randomPose(random, rig->jointCount(), 2.5F));
  for (EulerOrder order : {EulerOrder::ZXY, EulerOrder::ZYX, EulerOrder::YXZ}) {
    for (double units : {1.0, 100.0}) {
      const BvhWriteOptions options{.rotationOrder = order, .unitsPerMetre = units};
      const auto text = formatBvh(*rig, poses, 30.0, options);
      ASSERT_TRUE(text.isOk());
      const auto document = parseBvh(*text, "round trip");
      ASSERT_TRUE(document.isOk()) << document.status().describe();
      EXPECT_EQ(document->frameCount, 12);
      EXPECT_NEAR(document->frameTime, 1.0 / 30.0, 1e-6);
      auto set = bvhJointSet(*document);
      ASSERT_TRUE(set.isOk());
      auto shared = std::make_shared<const JointSet>(std::move(set).value());
      for (int j = 0; j < shared->size(); ++j) {
        EXPECT_EQ(shared->joint(j).name, rig->jointSet().joint(j).name);
        EXPECT_EQ(shared->parent(j), rig->jointSet().parent(j));
      }
      const BvhImportOptions import{.metresPerUnit = 1.0 / units};
      const auto readRig = bvhRig(*document, shared, import);
      const auto readPoses = bvhPoses(*document, import);
      ASSERT_TRUE(readRig.isOk() && readPoses.isOk());
      EXPECT_LT(maxDistance(rigPositions(*rig, poses), rigPositions(*readRig, *readPoses)), 1e-4F)
          << toString(order) << " " << units;
      const auto track = bvhTrack(*document, shared, import);
      ASSERT_TRUE(track.isOk());
      for (int f = 0; f < 12; ++f) {
        const auto expected = rig->toPositions(poses[static_cast<std::size_t>(f)]);
        for (int j = 0; j < shared->size(); ++j) {
          EXPECT_LT((track->position(f, j) - expected[static_cast<std::size_t>(j)]).norm(), 1e-4F);
        }
      }
    }
  }
}

TEST(Bvh, WritesAtomicallyAndRefusesBadInput) {
  test::ScratchDir scratch("bvh");
  auto rig = test::sharedRig(JointSet::kinectV1());
  const std::vector<LocalPose> poses(3, LocalPose::identity(rig->jointCount()));
  ASSERT_TRUE(writeBvh(scratch / "a.bvh", *rig, poses, 30.0).isOk());
  EXPECT_TRUE(readBvh(scratch / "a.bvh").isOk());
  EXPECT_FALSE(writeBvh(scratch / "missing" / "a.bvh", *rig, poses, 30.0).isOk());
  EXPECT_FALSE(std::filesystem::exists(scratch / "missing"));
  EXPECT_FALSE(writeBvh(scratch / "b.bvh", *rig, poses, 0.0).isOk());
  EXPECT_FALSE(writeBvh(scratch / "b.bvh", *rig, poses, 30.0, {.unitsPerMetre = -1}).isOk());
  std::vector<LocalPose> wrong(1, LocalPose::identity(3));
  EXPECT_FALSE(writeBvh(scratch / "b.bvh", *rig, wrong, 30.0).isOk());
  EXPECT_FALSE(std::filesystem::exists(scratch / "b.bvh"));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(scratch.path()))
    ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
}

TEST(Bvh, TrackExportSolvesOntoARig) {
  test::ScratchDir scratch("bvh-track");
  auto rig = test::sharedRig(JointSet::kinectV1());
  FixtureRandom random(8);
  SkeletonTrack track("stitched", TrackRole::Derived, sharedJointSet(JointSet::kinectV1()));
  std::vector<std::vector<Eigen::Vector3f>> expected;
  for (int f = 0; f < 10; ++f) {
    expected.push_back(rig->toPositions(test::randomPose(random, rig->jointCount(), 1.0F)));
    track.appendFrame(f / 30.0, expected.back(),
                      std::vector<TrackingState>(20, TrackingState::Tracked),
                      std::vector<float>(20, 1.0F));
  }
  ASSERT_TRUE(writeTrackBvh(scratch / "t.bvh", track, 30.0).isOk());
  const auto document = readBvh(scratch / "t.bvh");
  ASSERT_TRUE(document.isOk());
  ASSERT_EQ(document->frameCount, 10);
  std::vector<Eigen::Vector3d> world;
  for (int f = 0; f < 10; ++f) {
    document->globalPositions(f, world);
    for (int j = 0; j < 20; ++j) {
      const Eigen::Vector3f p =
          bvhToOptical(world[static_cast<std::size_t>(j)].cast<float>().eval());
      EXPECT_LT((p - expected[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)]).norm(),
                1e-4F);
    }
  }
}

TEST(BvhReader, ReportsWhereAFileIsWrong) {
  const std::string good =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  JOINT Leg\n  {\n    OFFSET 0 -1 0\n    CHANNELS 3 "
      "Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 -1 0\n    }\n  }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: .0333333\n0 1 0 0 0 0 0 0 90\n0 1 0 0 0 0 0 0 0\n";
  const auto document = parseBvh(good, "good.bvh");
  ASSERT_TRUE(document.isOk()) << document.status().describe();
  EXPECT_NEAR(document->frameTime, 0.0333333, 1e-9);
  std::vector<Eigen::Vector3d> world;
  document->globalPositions(0, world);
  EXPECT_LT((world[1] - Eigen::Vector3d(0, 0, 0)).norm(), 1e-9);  // hips at y = 1, leg 1 down

  auto expectError = [](const std::string& text, StatusCode code, std::int64_t line) {
    const auto result = parseBvh(text, "bad.bvh");
    ASSERT_FALSE(result.isOk());
    EXPECT_EQ(result.status().code(), code) << result.status().describe();
    EXPECT_EQ(result.status().where().line, line) << result.status().describe();
    EXPECT_EQ(result.status().where().file, "bad.bvh");
  };
  auto replace = [&](std::string from, std::string to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  expectError(
      replace("Zrotation Xrotation Yrotation\n    End", "Zrotation Wrotation Yrotation\n    End"),
      StatusCode::Malformed, 9);
  expectError(replace("OFFSET 0 -1 0\n    CHANNELS", "OFFSET 0 -x 0\n    CHANNELS"),
              StatusCode::Malformed, 8);
  expectError(replace("Frames: 2", "Frames: 3"), StatusCode::Truncated, 20);  // where it ends
  expectError(replace("Frames: 2", "Frames: 1"), StatusCode::Malformed, 20);  // the extra frame
  expectError(replace("Frame Time: .0333333", "Frame Time: -1"), StatusCode::Malformed, 18);
  expectError(good.substr(0, good.find("MOTION")) + "ROOT Other\n", StatusCode::Unsupported, 16);
  expectError(good.substr(0, good.find("  }\n}")), StatusCode::Truncated, 13);
  expectError(replace("0 1 0 0 0 0 0 0 90", "0 1 0 0 nan 0 0 0 90"), StatusCode::Malformed, 19);
  // A count no integer holds (found by the BVH fuzzer): refused, never converted.
  expectError(replace("Frames: 2", "Frames: 1e93"), StatusCode::Malformed, 17);
  expectError("HIERARCHY\n", StatusCode::Truncated, 1);
  EXPECT_EQ(readBvh("/nonexistent/x.bvh").status().code(), StatusCode::NotFound);
}

TEST(BvhReader, CmuJumpHasBonesOfAPersonInMetres) {
  SEGUE_REQUIRE_SHARED_DATA("cmu_bvh/01_01.bvh", file);
  const auto document = readBvh(file);
  ASSERT_TRUE(document.isOk()) << document.status().describe();
  EXPECT_EQ(document->joints.size(), 31U);
  EXPECT_EQ(document->frameCount, 2752);
  EXPECT_NEAR(document->frameTime, 1.0 / 120.0, 1e-6);
  auto set = std::make_shared<const JointSet>(bvhJointSet(*document, "cmu").value());
  const BvhImportOptions import{.metresPerUnit = 0.0564};  // CMU length unit, about 5.64 cm
  const auto track = bvhTrack(*document, set, import);
  ASSERT_TRUE(track.isOk());
  auto length = [&](std::int64_t f, const char* a, const char* b) {
    return (track->position(f, *set->indexOf(a)) - track->position(f, *set->indexOf(b))).norm();
  };
  for (std::int64_t f : {0, 500, 1500, 2700}) {
    EXPECT_GT(length(f, "LeftUpLeg", "LeftLeg"), 0.35F) << f;  // thigh
    EXPECT_LT(length(f, "LeftUpLeg", "LeftLeg"), 0.50F) << f;
    EXPECT_GT(length(f, "RightArm", "RightForeArm"), 0.22F) << f;  // upper arm
    EXPECT_LT(length(f, "RightArm", "RightForeArm"), 0.40F) << f;
  }
  // Frame 0 is a T-pose: the head joint (the base of the skull) above the toes by most of a
  // person's height (optical: up is -y).
  const float height = track->position(0, *set->indexOf("LeftToeBase")).y() -
                       track->position(0, *set->indexOf("Head")).y();
  EXPECT_GT(height, 1.3F);
  EXPECT_LT(height, 2.0F);
  // The rig from the file's offsets reproduces the file's own kinematics.
  const auto rig = bvhRig(*document, set, import);
  const auto poses = bvhPoses(*document, import);
  ASSERT_TRUE(rig.isOk() && poses.isOk());
  for (std::int64_t f : {0, 1000, 2000}) {
    const auto positions = rig->toPositions((*poses)[static_cast<std::size_t>(f)]);
    for (int j = 0; j < set->size(); ++j) {
      EXPECT_LT((positions[static_cast<std::size_t>(j)] - track->position(f, j)).norm(), 1e-4F);
    }
  }
}

TEST(BvhReader, ReadsOtherRotationOrdersAndUnits) {
  SEGUE_REQUIRE_SHARED_DATA("cmu_bvh/05_01_dazfriendly.bvh", file);
  const auto document = readBvh(file);
  ASSERT_TRUE(document.isOk()) << document.status().describe();
  EXPECT_EQ(document->joints.size(), 165U);
  EXPECT_EQ(document->frameCount, 599);
  EXPECT_EQ(document->joints[1].channels[1], BvhChannel::Xrotation);  // Z X Y
  auto set = std::make_shared<const JointSet>(bvhJointSet(*document, "daz").value());
  const auto track = bvhTrack(*document, set, {.metresPerUnit = 0.01});
  ASSERT_TRUE(track.isOk());
  auto length = [&](const char* a, const char* b) {
    const auto ia = set->indexOf(a);
    const auto ib = set->indexOf(b);
    EXPECT_TRUE(ia && ib) << a << " " << b;
    return ia && ib ? (track->position(300, *ia) - track->position(300, *ib)).norm() : 0.0F;
  };
  for (const auto& [upper, lower] : {std::pair{"rhip", "rknee"}, std::pair{"lhip", "lknee"}}) {
    EXPECT_GT(length(upper, lower), 0.3F) << upper;  // thigh, centimetres read as metres
    EXPECT_LT(length(upper, lower), 0.55F) << upper;
  }
  EXPECT_GT(length("rknee", "rfoot"), 0.35F);  // shin
  EXPECT_LT(length("rknee", "rfoot"), 0.55F);
}

}  // namespace
}  // namespace segue
