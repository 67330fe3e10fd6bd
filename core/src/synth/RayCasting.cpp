#include "segue/synth/RayCasting.h"

#include <algorithm>
#include <cmath>

namespace segue {
namespace {

using Eigen::Vector3d;

// Smallest root of a t^2 + 2 b t + c = 0 above minT (the near one first: the camera is outside
// every surface, so that is where the ray enters).
bool nearestRoot(double a, double b, double c, double minT, double& t) {
  const double discriminant = b * b - a * c;
  if (discriminant < 0.0 || a <= 0.0) return false;
  const double root = std::sqrt(discriminant);
  t = (-b - root) / a;
  if (t > minT) return true;
  t = (-b + root) / a;
  return t > minT;
}

bool intersectSphere(const Vector3d& origin, const Vector3d& direction, const Vector3d& centre,
                     double radius, double minT, double& t) {
  const Vector3d oc = origin - centre;
  return nearestRoot(direction.squaredNorm(), oc.dot(direction), oc.squaredNorm() - radius * radius,
                     minT, t);
}

}  // namespace

bool intersectCapsule(const Vector3d& origin, const Vector3d& direction, const Vector3d& a,
                      const Vector3d& b, double radius, double minT, RayHit& hit) {
  const Vector3d axis = b - a;
  const double axisLength2 = axis.squaredNorm();
  const Vector3d oa = origin - a;
  double best = INFINITY;

  // Side of the cylinder: the ray's components perpendicular to the axis.
  if (axisLength2 > 0.0) {
    const double dAxis = direction.dot(axis);
    const double oAxis = oa.dot(axis);
    const double qa = axisLength2 * direction.squaredNorm() - dAxis * dAxis;
    const double qb = axisLength2 * oa.dot(direction) - oAxis * dAxis;
    const double qc =
        axisLength2 * oa.squaredNorm() - oAxis * oAxis - radius * radius * axisLength2;
    double t = 0.0;
    if (qa > 1e-14 * axisLength2 && nearestRoot(qa, qb, qc, minT, t)) {
      const double along = oAxis + t * dAxis;  // axis coordinate times |axis|
      if (along >= 0.0 && along <= axisLength2) best = t;
    }
  }
  // End caps: a hit on the side is always nearer than a cap hit that lies beyond it.
  double t = 0.0;
  if (intersectSphere(origin, direction, a, radius, minT, t) && t < best) best = t;
  if (intersectSphere(origin, direction, b, radius, minT, t) && t < best) best = t;
  if (!std::isfinite(best)) return false;

  hit.t = best;
  const Vector3d p = origin + best * direction;
  const double s = axisLength2 > 0.0 ? std::clamp((p - a).dot(axis) / axisLength2, 0.0, 1.0) : 0.0;
  hit.normal = (p - (a + s * axis)).normalized();
  return true;
}

bool intersectEllipsoid(const Vector3d& origin, const Vector3d& direction, const Vector3d& centre,
                        const Eigen::Matrix3d& axes, const Vector3d& radii, double minT,
                        RayHit& hit) {
  // In the ellipsoid's scaled frame it is the unit sphere.
  const Vector3d o = (axes.transpose() * (origin - centre)).cwiseQuotient(radii);
  const Vector3d d = (axes.transpose() * direction).cwiseQuotient(radii);
  double t = 0.0;
  if (!nearestRoot(d.squaredNorm(), o.dot(d), o.squaredNorm() - 1.0, minT, t)) return false;
  hit.t = t;
  // Gradient of |x / r|^2 is x / r^2, i.e. the scaled point divided by r once more.
  const Vector3d local = (o + t * d).cwiseQuotient(radii);
  hit.normal = (axes * local).normalized();
  return true;
}

bool intersectPlane(const Vector3d& origin, const Vector3d& direction, const Plane& plane,
                    double minT, RayHit& hit) {
  const double along = plane.normal.dot(direction);
  if (std::abs(along) < 1e-12) return false;
  const double t = (plane.offset - plane.normal.dot(origin)) / along;
  if (!(t > minT)) return false;
  hit.t = t;
  hit.normal = plane.normal;
  return true;
}

bool intersectPrimitive(const Vector3d& origin, const Vector3d& direction,
                        const BodyPrimitive& primitive, double minT, RayHit& hit) {
  if (primitive.shape == BodyPrimitive::Shape::Capsule) {
    return intersectCapsule(origin, direction, primitive.a, primitive.b, primitive.radius, minT,
                            hit);
  }
  return intersectEllipsoid(origin, direction, primitive.centre, primitive.axes, primitive.radii,
                            minT, hit);
}

}  // namespace segue
