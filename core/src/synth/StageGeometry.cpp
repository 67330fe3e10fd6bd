#include "segue/synth/StageGeometry.h"

#include <Eigen/Geometry>
#include <cmath>

namespace segue {
namespace {

constexpr double kDeg = M_PI / 180.0;

Status invalid(const std::string& message) {
  return Status(StatusCode::InvalidArgument, message);
}

}  // namespace

Status CameraRig::validate() const {
  SEGUE_RETURN_IF_ERROR(intrinsics.validate());
  if (!(fps > 0.0 && fps <= 1000.0)) return invalid("fps must be in (0, 1000]");
  if (!(heightMetres > 0.05 && heightMetres < 3.0)) {
    return invalid("camera height must be in 0.05..3 m");
  }
  if (!(std::abs(pitchDegrees) <= 45.0)) return invalid("camera pitch must be within +-45 deg");
  return Status::ok();
}

Status StageLayout::validate() const {
  if (!(personDistanceMetres >= 0.8 && personDistanceMetres <= 8.0)) {
    return invalid("person distance must be in 0.8..8 m");
  }
  if (!(std::abs(personLateralMetres) <= 3.0)) return invalid("person lateral offset beyond 3 m");
  if (!(std::abs(personYawDegrees) <= 180.0)) return invalid("person yaw must be within +-180 deg");
  if (!(wallDistanceMetres >= personDistanceMetres + 0.6 && wallDistanceMetres <= 20.0)) {
    return invalid("the wall must stand 0.6 m or more behind the person and within 20 m");
  }
  return Status::ok();
}

Status Occluder::validate() const {
  if (!(distanceMetres >= 0.6 && distanceMetres <= 20.0)) {
    return Status(StatusCode::InvalidArgument, "occluder distance must be in 0.6..20 m",
                  Location{.field = "distance"});
  }
  if (!(std::abs(lateralMetres) <= 10.0)) {
    return Status(StatusCode::InvalidArgument, "occluder lateral offset beyond 10 m",
                  Location{.field = "lateral"});
  }
  if (!(bottomMetres >= 0.0 && bottomMetres <= 5.0)) {
    return Status(StatusCode::InvalidArgument, "occluder bottom must be in 0..5 m above the floor",
                  Location{.field = "bottom"});
  }
  if (!(heightMetres > 0.0 && heightMetres <= 5.0)) {
    return Status(StatusCode::InvalidArgument, "occluder height must be in (0, 5] m",
                  Location{.field = "height"});
  }
  const bool box = shape == Shape::Box;
  if (box && !(widthMetres > 0.0 && widthMetres <= 10.0)) {
    return Status(StatusCode::InvalidArgument, "occluder width must be in (0, 10] m",
                  Location{.field = "width"});
  }
  if (box && !(depthMetres > 0.0 && depthMetres <= 10.0)) {
    return Status(StatusCode::InvalidArgument, "occluder depth must be in (0, 10] m",
                  Location{.field = "depth"});
  }
  if (!box && !(radiusMetres > 0.0 && radiusMetres <= 2.0)) {
    return Status(StatusCode::InvalidArgument, "occluder radius must be in (0, 2] m",
                  Location{.field = "radius"});
  }
  // The camera must see it from outside: its near side stays 0.3 m ahead of the lens.
  const double nearSide = distanceMetres - (box ? depthMetres / 2.0 : radiusMetres);
  if (!(nearSide >= 0.3)) {
    return Status(StatusCode::InvalidArgument,
                  "the occluder's near side must stand at least 0.3 m in front of the camera",
                  Location{.field = "distance"});
  }
  return Status::ok();
}

Solid StageGeometry::solidOf(const Occluder& occluder) const {
  // Level camera frame: x right, y down, z forward, floor at y = camera height.
  Solid solid;
  solid.shape = occluder.shape == Occluder::Shape::Box ? Solid::Shape::Box : Solid::Shape::Cylinder;
  const double halfHeight = occluder.heightMetres / 2.0;
  const Eigen::Vector3d levelCentre(occluder.lateralMetres,
                                    cameraHeightMetres - occluder.bottomMetres - halfHeight,
                                    occluder.distanceMetres);
  solid.centre = tilt * levelCentre;
  solid.axes = tilt;
  solid.halfExtents =
      occluder.shape == Occluder::Shape::Box
          ? Eigen::Vector3d(occluder.widthMetres / 2.0, halfHeight, occluder.depthMetres / 2.0)
          : Eigen::Vector3d(occluder.radiusMetres, halfHeight, occluder.radiusMetres);
  return solid;
}

StageGeometry StageGeometry::from(const CameraRig& camera, const StageLayout& stage) {
  // Level camera frame L: optical axes before the pitch, origin at the camera, floor at y = h.
  // Stage -> L flips y and z (stage y is up and z points at the camera), turns by the yaw and
  // moves to the person's spot on the floor; L -> optical tilts by the pitch.
  const double pitch = camera.pitchDegrees * kDeg;
  Eigen::Matrix3d tilt;
  tilt << 1.0, 0.0, 0.0,                       //
      0.0, std::cos(pitch), -std::sin(pitch),  //
      0.0, std::sin(pitch), std::cos(pitch);
  const Eigen::Matrix3d flip = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(stage.personYawDegrees * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();

  StageGeometry g;
  g.rotation = tilt * flip * yaw;
  g.translation = tilt * Eigen::Vector3d(stage.personLateralMetres, camera.heightMetres,
                                         stage.personDistanceMetres);
  // Normals face the camera: the floor's points up, the wall's back toward the camera.
  g.floor.normal = tilt * Eigen::Vector3d(0.0, -1.0, 0.0);
  g.floor.offset = -camera.heightMetres;
  g.wall.normal = tilt * Eigen::Vector3d(0.0, 0.0, -1.0);
  g.wall.offset = -stage.wallDistanceMetres;
  g.tilt = tilt;
  g.cameraHeightMetres = camera.heightMetres;
  return g;
}

}  // namespace segue
