// The animated character of the transition preview and the animation export: the body mesh is
// the body model's capsules and ellipsoids for the pose, and the offscreen export writes one
// PNG per frame of the stated size with the character on it.
#include "segue/render/CharacterScene.h"

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>

#include <cmath>

#include "TestPaths.h"
#include "segue/render/AnimationExport.h"
#include "segue/synth/BodyModel.h"

namespace segue::render {
namespace {

// A standing Kinect v1 pose from the body model's rest offsets, 2.5 m in front of the camera
// (body frame x left, y up, z forward -> optical x, -y, -z: the person faces the camera).
std::vector<Eigen::Vector3f> standingPose(float sideways = 0.0F) {
  const BodyModel model = BodyModel::create(BodyParameters{}).value();
  const JointSet& set = JointSet::kinectV1();
  std::vector<Eigen::Vector3f> joints(static_cast<std::size_t>(set.size()));
  for (int j = 0; j < set.size(); ++j) {
    const Eigen::Vector3d offset = model.restOffset(j);
    const Eigen::Vector3f optical(static_cast<float>(offset.x()), -static_cast<float>(offset.y()),
                                  -static_cast<float>(offset.z()));
    const int parent = set.joint(j).parent;
    joints[static_cast<std::size_t>(j)] = parent < 0
                                              ? Eigen::Vector3f(sideways, 0.0F, 2.5F) + optical
                                              : joints[static_cast<std::size_t>(parent)] + optical;
  }
  return joints;
}

double distanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t =
      ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

TEST(CharacterScene, BodyMeshIsTheBodyModelsPrimitivesForThePose) {
  vtkNew<vtkRenderer> renderer;
  CharacterScene scene(renderer);
  const std::vector<Eigen::Vector3f> pose = standingPose();
  scene.setPose(pose, JointSet::kinectV1());
  EXPECT_EQ(scene.skeletonJointCount(), 20);
  ASSERT_EQ(scene.bodyPrimitiveCount(), kBodyPrimitiveCount);
  EXPECT_TRUE(scene.bodyVisible());
  vtkPolyData* body = scene.bodyData();
  const vtkIdType perPrimitive = body->GetNumberOfPoints() / kBodyPrimitiveCount;
  ASSERT_GT(perPrimitive, 20);
  ASSERT_EQ(body->GetNumberOfPoints(), perPrimitive * kBodyPrimitiveCount);
  // Every point of a primitive lies on its surface: at its radius from a capsule's segment,
  // at the ellipsoid's surface (signed distance zero).
  for (int p = 0; p < kBodyPrimitiveCount; ++p) {
    const BodyPrimitive& primitive = scene.bodyPrimitives()[static_cast<std::size_t>(p)];
    for (vtkIdType k = 0; k < perPrimitive; ++k) {
      double xyz[3];
      body->GetPoint(p * perPrimitive + k, xyz);
      const Eigen::Vector3d point(xyz[0], xyz[1], xyz[2]);
      if (primitive.shape == BodyPrimitive::Shape::Capsule) {
        EXPECT_NEAR(distanceToSegment(point, primitive.a, primitive.b), primitive.radius, 1e-5)
            << toString(primitive.part);
      } else {
        EXPECT_NEAR(primitive.signedDistance(point), 0.0, 1e-5) << toString(primitive.part);
      }
    }
  }
  // The body follows the pose: moved half a metre sideways, every point moves with it.
  double before[6];
  body->GetBounds(before);
  scene.setPose(standingPose(0.5F), JointSet::kinectV1());
  double after[6];
  scene.bodyData()->GetBounds(after);
  EXPECT_NEAR(after[0] - before[0], 0.5, 1e-5);
  EXPECT_NEAR(after[1] - before[1], 0.5, 1e-5);
  // A set without every Kinect v1 landmark (OpenNI's 15 joints have no wrists) draws no body.
  const JointSet& openNI = JointSet::openNI();
  const JointMapping mapping = JointMapping::between(JointSet::kinectV1(), openNI);
  if (mapping.matchedCount() < JointSet::kinectV1().size()) {
    scene.setPose(std::vector<Eigen::Vector3f>(15, Eigen::Vector3f(0.0F, 0.0F, 2.0F)), openNI);
    EXPECT_EQ(scene.bodyPrimitiveCount(), 0);
    EXPECT_FALSE(scene.bodyVisible());
    EXPECT_EQ(scene.skeletonJointCount(), 15);
  }
}

TEST(AnimationExport, WritesOnePngPerFrameWithTheCharacterOnIt) {
  std::vector<Eigen::Vector3f> frames;
  for (int f = 0; f < 3; ++f) {
    const auto pose = standingPose(0.2F * static_cast<float>(f));
    frames.insert(frames.end(), pose.begin(), pose.end());
  }
  test::ScratchDir scratch("character-export");
  const AnimationRenderOptions options{.width = 96, .height = 72};
  const Status written =
      writeAnimationPngSequence(JointSet::kinectV1(), frames, options, scratch.path(), "walk");
  ASSERT_TRUE(written.isOk()) << written.describe();
  for (int f = 0; f < 3; ++f) {
    const std::filesystem::path file = sequenceFramePath(scratch.path(), "walk", f);
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    int dims[3];
    reader->GetOutput()->GetDimensions(dims);
    EXPECT_EQ(dims[0], 96);
    EXPECT_EQ(dims[1], 72);
    // The torso's blue-grey (150, 160, 185) shaded: pixels clearly bluer than the background.
    int body = 0;
    for (int y = 0; y < dims[1]; ++y) {
      for (int x = 0; x < dims[0]; ++x) {
        const auto* rgb =
            static_cast<const unsigned char*>(reader->GetOutput()->GetScalarPointer(x, y, 0));
        if (rgb[2] > 90 && rgb[0] > 60) ++body;
      }
    }
    EXPECT_GT(body, 96 * 72 / 50) << "frame " << f;
  }
  EXPECT_FALSE(std::filesystem::exists(sequenceFramePath(scratch.path(), "walk", 3)));
  // Odd sizes and frames that are not whole poses are refused.
  EXPECT_FALSE(writeAnimationPngSequence(JointSet::kinectV1(), frames,
                                         AnimationRenderOptions{.width = 95}, scratch.path())
                   .isOk());
  frames.pop_back();
  EXPECT_FALSE(
      writeAnimationPngSequence(JointSet::kinectV1(), frames, options, scratch.path()).isOk());
}

}  // namespace
}  // namespace segue::render
