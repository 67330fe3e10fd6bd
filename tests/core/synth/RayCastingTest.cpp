// Intersections against hand-computed cases, and the renderer's exact depth on a single sphere.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "segue/synth/DepthRenderer.h"
#include "segue/synth/RayCasting.h"

namespace segue {
namespace {

using Eigen::Vector3d;

const Vector3d kOrigin = Vector3d::Zero();

TEST(RayCasting, CapsuleSideAtKnownDistance) {
  // Axis along x at y = 0, z = 2, radius 0.05: any ray in the y = 0 plane meets the side at
  // depth 1.95 (its distance to the axis is |z - 2|).
  RayHit hit;
  ASSERT_TRUE(intersectCapsule(kOrigin, {0.1, 0.0, 1.0}, {-0.5, 0.0, 2.0}, {0.5, 0.0, 2.0}, 0.05,
                               0.0, hit));
  EXPECT_NEAR(hit.t, 1.95, 1e-12);
  EXPECT_NEAR(hit.normal.z(), -1.0, 1e-12);
  // Beyond the segment's end the rounded cap is hit: end at x = 0.5, ray toward x = 0.52 at
  // depth 2, cap sphere radius 0.05 around (0.5, 0, 2).
  const Vector3d direction(0.52 / 2.0, 0.0, 1.0);
  ASSERT_TRUE(
      intersectCapsule(kOrigin, direction, {-0.5, 0.0, 2.0}, {0.5, 0.0, 2.0}, 0.05, 0.0, hit));
  const Vector3d p = hit.t * direction;
  EXPECT_NEAR((p - Vector3d(0.5, 0.0, 2.0)).norm(), 0.05, 1e-12);
  EXPECT_LT(p.z(), 2.0);
  // A ray passing beside the capsule misses.
  EXPECT_FALSE(intersectCapsule(kOrigin, {0.4, 0.0, 1.0}, {-0.5, 0.0, 2.0}, {0.5, 0.0, 2.0}, 0.05,
                                0.0, hit));
}

TEST(RayCasting, BoxAndCylinderSolids) {
  // A box 1 m wide, 0.6 m high and 0.4 m deep centred 2.2 m ahead: its front face is at 2.0.
  Solid box;
  box.centre = {0.0, 0.3, 2.2};
  box.halfExtents = {0.5, 0.3, 0.2};
  RayHit hit;
  ASSERT_TRUE(intersectSolid(kOrigin, {0.1, 0.1, 1.0}, box, 0.0, hit));
  EXPECT_NEAR(hit.t, 2.0, 1e-12);
  EXPECT_NEAR(hit.normal.z(), -1.0, 1e-12);
  EXPECT_FALSE(intersectSolid(kOrigin, {0.0, -0.1, 1.0}, box, 0.0, hit));  // above it
  // Lowered by 0.2 m, the camera looks down on its top face (y = 0.2, normal up: -y).
  Solid low = box;
  low.centre.y() = 0.5;
  ASSERT_TRUE(intersectSolid(kOrigin, {0.0, 0.2 / 2.2, 1.0}, low, 0.0, hit));
  EXPECT_NEAR(hit.t, 2.2, 1e-12);
  EXPECT_NEAR(hit.normal.y(), -1.0, 1e-12);
  EXPECT_FALSE(intersectSolid(kOrigin, {0.3, 0.1, 1.0}, box, 0.0, hit));  // beside it
  // A box turned 90 degrees about y swaps its width and depth.
  Solid turned = box;
  turned.axes = Eigen::AngleAxisd(M_PI / 2.0, Vector3d::UnitY()).toRotationMatrix();
  ASSERT_TRUE(intersectSolid(kOrigin, {0.0, 0.1, 1.0}, turned, 0.0, hit));
  EXPECT_NEAR(hit.t, 1.7, 1e-12);

  // An upright cylinder of radius 0.1 at x = 0.2, z = 2, from y = -1 to y = 1.
  Solid pillar;
  pillar.shape = Solid::Shape::Cylinder;
  pillar.centre = {0.2, 0.0, 2.0};
  pillar.halfExtents = {0.1, 1.0, 0.1};
  ASSERT_TRUE(intersectSolid(kOrigin, {0.1, 0.0, 1.0}, pillar, 0.0, hit));
  const Vector3d p = hit.t * Vector3d(0.1, 0.0, 1.0);
  EXPECT_NEAR(std::hypot(p.x() - 0.2, p.z() - 2.0), 0.1, 1e-12);
  EXPECT_NEAR(hit.normal.y(), 0.0, 1e-12);
  EXPECT_LT(hit.normal.z(), 0.0);                                            // facing the camera
  EXPECT_FALSE(intersectSolid(kOrigin, {0.1, 0.6, 1.0}, pillar, 0.0, hit));  // below its foot
  EXPECT_FALSE(intersectSolid(kOrigin, {0.0, 0.0, 1.0}, pillar, 0.0, hit));  // beside it
}

TEST(RayCasting, DegenerateCapsuleIsASphere) {
  RayHit hit;
  ASSERT_TRUE(
      intersectCapsule(kOrigin, {0.0, 0.0, 1.0}, {0.0, 0.0, 2.0}, {0.0, 0.0, 2.0}, 0.25, 0.0, hit));
  EXPECT_NEAR(hit.t, 1.75, 1e-12);
  EXPECT_NEAR(hit.normal.z(), -1.0, 1e-12);
}

TEST(RayCasting, EllipsoidAlignedAndRotated) {
  RayHit hit;
  ASSERT_TRUE(intersectEllipsoid(kOrigin, {0.0, 0.0, 1.0}, {0.0, 0.0, 3.0},
                                 Eigen::Matrix3d::Identity(), {0.2, 0.3, 0.1}, 0.0, hit));
  EXPECT_NEAR(hit.t, 2.9, 1e-12);
  // Turned 90 degrees about y: the 0.2 semi-axis now lies along z.
  const Eigen::Matrix3d turned =
      Eigen::AngleAxisd(M_PI / 2.0, Vector3d::UnitY()).toRotationMatrix();
  ASSERT_TRUE(intersectEllipsoid(kOrigin, {0.0, 0.0, 1.0}, {0.0, 0.0, 3.0}, turned, {0.2, 0.3, 0.1},
                                 0.0, hit));
  EXPECT_NEAR(hit.t, 2.8, 1e-12);
  EXPECT_NEAR(hit.normal.z(), -1.0, 1e-12);
  // Off-centre ray at x = 0.1 on the aligned one: (0.1/0.2)^2 + ((z-3)/0.1)^2 = 1.
  const double expected = 3.0 - 0.1 * std::sqrt(1.0 - 0.25);
  ASSERT_TRUE(intersectEllipsoid(kOrigin, {0.1 / expected, 0.0, 1.0}, {0.0, 0.0, 3.0},
                                 Eigen::Matrix3d::Identity(), {0.2, 0.3, 0.1}, 0.0, hit));
  EXPECT_NEAR(hit.t, expected, 1e-9);
}

TEST(RayCasting, PlaneAndMisses) {
  const Plane floor{{0.0, -1.0, 0.0}, -1.0};  // y = 1, normal up toward the camera
  RayHit hit;
  ASSERT_TRUE(intersectPlane(kOrigin, {0.0, 0.5, 1.0}, floor, 0.0, hit));
  EXPECT_NEAR(hit.t, 2.0, 1e-12);
  EXPECT_FALSE(intersectPlane(kOrigin, {0.0, -0.5, 1.0}, floor, 0.0, hit));  // looking up
  EXPECT_FALSE(intersectPlane(kOrigin, {0.0, 0.0, 1.0}, floor, 0.0, hit));   // parallel
  EXPECT_FALSE(intersectEllipsoid(kOrigin, {0.0, 0.0, -1.0}, {0.0, 0.0, 3.0},
                                  Eigen::Matrix3d::Identity(), {0.2, 0.3, 0.1}, 0.0, hit));
}

TEST(DepthRenderer, SphereGivesExactDepthAtItsCentrePixel) {
  const Intrinsics k = Intrinsics::kinectV1();
  // Centre the sphere on pixel (320, 240)'s ray, 2 m away along z, radius 0.25.
  const Vector3d ray((320 - k.cx) / k.fx, (240 - k.cy) / k.fy, 1.0);
  const Vector3d centre = 2.0 * ray;
  const BodyPrimitive sphere = BodyPrimitive::capsule(BodyPart::Head, centre, centre, 0.25);
  const RenderScene scene{std::span<const BodyPrimitive>(&sphere, 1), {}};
  DepthNoiseParameters noise;
  noise.enabled = false;
  RenderWorkspace workspace;
  DepthFrame depth;
  renderDepth(k, scene, noise, 1, 0, workspace, depth);
  ASSERT_EQ(depth.width(), 640);
  ASSERT_EQ(depth.height(), 480);
  // t = 2 - r / |ray| along a ray whose z step is 1: 1.75 m less 0.2 um.
  EXPECT_EQ(depth.at(320, 240), 1750);
  EXPECT_NEAR(workspace.exactDepth()[240 * 640 + 320], 2.0 - 0.25 / ray.norm(), 1e-6);
  EXPECT_EQ(depth.at(0, 0), 0);  // nothing else in the scene
  // The silhouette is a disc of angular radius asin(r / d): about pi (f tan)^2 pixels.
  const double halfAngle = std::asin(0.25 / centre.norm());
  const double expectedArea = M_PI * std::pow(k.fx * std::tan(halfAngle), 2);
  EXPECT_NEAR(static_cast<double>(depth.validPixelCount()), expectedArea, 0.01 * expectedArea);
}

TEST(DepthRenderer, NearestSurfaceWinsAndLabelsSayWhich) {
  const Intrinsics k = Intrinsics::kinectV1();
  const std::array<BodyPrimitive, 2> body{
      BodyPrimitive::capsule(BodyPart::ForearmLeft, {-0.3, 0.0, 2.0}, {0.3, 0.0, 2.0}, 0.05),
      BodyPrimitive::ellipsoid(BodyPart::Chest, {0.0, 0.0, 2.5}, Eigen::Matrix3d::Identity(),
                               {0.3, 0.3, 0.1})};
  const std::array<Plane, 1> wall{Plane{{0.0, 0.0, -1.0}, -4.0}};
  const RenderScene scene{body, wall};
  DepthNoiseParameters noise;
  noise.enabled = false;
  RenderWorkspace workspace;
  DepthFrame depth;
  renderDepth(k, scene, noise, 1, 0, workspace, depth);
  // Row 240 is 0.5 px below the capsule's axis: depth 1.95 plus a hair.
  const auto at = [&](int u, int v) {
    return workspace.surfaces()[static_cast<std::size_t>(v * 640 + u)];
  };
  EXPECT_EQ(at(320, 240), 0);
  EXPECT_EQ(depth.at(320, 240), 1950);
  EXPECT_EQ(at(320, 300), 1);  // below the capsule: the ellipsoid
  EXPECT_EQ(depth.at(320, 300),
            static_cast<int>(std::lround(1000.0 * workspace.exactDepth()[300 * 640 + 320])));
  EXPECT_EQ(at(5, 5), 2);  // the wall
  EXPECT_EQ(depth.at(5, 5), 4000);
}

}  // namespace
}  // namespace segue
