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

bool intersectSolid(const Vector3d& origin, const Vector3d& direction, const Solid& solid,
                    double minT, RayHit& hit) {
  // In the solid's own frame: a box is three slabs, a cylinder a disc in x-z swept along y.
  const Vector3d o = solid.axes.transpose() * (origin - solid.centre);
  const Vector3d d = solid.axes.transpose() * direction;
  const Vector3d& half = solid.halfExtents;
  double enter = -INFINITY;
  double leave = INFINITY;
  Vector3d enterNormal = Vector3d::Zero();
  Vector3d leaveNormal = Vector3d::Zero();
  // Clips [enter, leave] to the slab |o_i + t d_i| <= h along local axis i.
  auto slab = [&](int i, double h) {
    if (std::abs(d[i]) < 1e-15) return std::abs(o[i]) <= h;
    const double t0 = (-h - o[i]) / d[i];
    const double t1 = (h - o[i]) / d[i];
    const double sign = d[i] > 0.0 ? -1.0 : 1.0;  // the face the ray enters through
    const double tEntry = std::min(t0, t1);
    const double tExit = std::max(t0, t1);
    if (tEntry > enter) {
      enter = tEntry;
      enterNormal = Vector3d::Unit(i) * sign;
    }
    if (tExit < leave) {
      leave = tExit;
      leaveNormal = Vector3d::Unit(i) * -sign;
    }
    return enter <= leave;
  };
  if (solid.shape == Solid::Shape::Box) {
    if (!slab(0, half.x()) || !slab(1, half.y()) || !slab(2, half.z())) return false;
  } else {
    if (!slab(1, half.y())) return false;
    // The infinite cylinder x^2 + z^2 <= r^2.
    const double a = d.x() * d.x() + d.z() * d.z();
    const double b = o.x() * d.x() + o.z() * d.z();
    const double c = o.x() * o.x() + o.z() * o.z() - half.x() * half.x();
    if (a < 1e-15) {
      if (c > 0.0) return false;
    } else {
      const double discriminant = b * b - a * c;
      if (discriminant < 0.0) return false;
      const double root = std::sqrt(discriminant);
      const double t0 = (-b - root) / a;
      const double t1 = (-b + root) / a;
      if (t0 > enter) {
        enter = t0;
        enterNormal = Vector3d(o.x() + t0 * d.x(), 0.0, o.z() + t0 * d.z()).normalized();
      }
      if (t1 < leave) {
        leave = t1;
        leaveNormal = Vector3d(o.x() + t1 * d.x(), 0.0, o.z() + t1 * d.z()).normalized();
      }
      if (enter > leave) return false;
    }
  }
  // The camera is outside every solid, so the entry is the hit; the exit only when the ray
  // starts inside (minT past the entry).
  if (enter > minT) {
    hit.t = enter;
    hit.normal = solid.axes * enterNormal;
    return true;
  }
  if (leave > minT) {
    hit.t = leave;
    hit.normal = solid.axes * leaveNormal;
    return true;
  }
  return false;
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
