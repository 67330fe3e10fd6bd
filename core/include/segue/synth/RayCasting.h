#pragma once
// Exact ray intersections for depth rendering: capsules, ellipsoids and planes, nearest hit.
// Rays start at the camera centre; with a direction whose z component is 1 the hit parameter t
// is the depth z itself, which is what a depth camera reports.

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "segue/synth/BodyModel.h"

namespace segue {

// Points p with normal.dot(p) == offset; the normal faces the camera.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();
  double offset = 0.0;
  double signedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) - offset; }
};

// A solid standing in the scene that is not the person (an occluder: a table, a pillar). The
// box has half extents along the unit columns of `axes`; the cylinder's axis is the second
// column, with radius halfExtents.x() and half height halfExtents.y().
struct Solid {
  enum class Shape : std::uint8_t { Box, Cylinder };
  Shape shape = Shape::Box;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();
};

struct RayHit {
  double t = 0.0;                                    // ray parameter of the nearest hit
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, outward
};

// Each returns true and fills `hit` with the nearest intersection at t > minT, for the ray
// origin + t * direction (direction need not be unit).
bool intersectCapsule(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                      double minT, RayHit& hit);
bool intersectEllipsoid(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
                        const Eigen::Vector3d& radii, double minT, RayHit& hit);
bool intersectPlane(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                    const Plane& plane, double minT, RayHit& hit);
bool intersectSolid(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                    const Solid& solid, double minT, RayHit& hit);
bool intersectPrimitive(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        const BodyPrimitive& primitive, double minT, RayHit& hit);

}  // namespace segue
