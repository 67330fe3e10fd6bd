#pragma once
// Where camera, person, floor and wall are. The camera is a Kinect v1 on a stand: 640x480,
// fx = fy = 525 px, 30 fps, about 1 m above the floor, looking level at a person 2-3 m away in
// front of a wall. Everything synth produces is in the camera's optical frame (+x right,
// +y down, +z forward, metres).

#include <Eigen/Core>

#include "segue/capture/DepthFrame.h"
#include "segue/synth/RayCasting.h"
#include "segue/util/Status.h"

namespace segue {

struct CameraRig {
  Intrinsics intrinsics = Intrinsics::kinectV1();
  double fps = 30.0;
  double heightMetres = 1.0;  // optical centre above the floor
  double pitchDegrees = 0.0;  // positive tilts the camera down
  Status validate() const;
};

struct StageLayout {
  double personDistanceMetres = 2.6;  // along the floor, camera to the person's rest position
  double personLateralMetres = 0.0;   // toward the camera's right
  double personYawDegrees = 0.0;      // 0 faces the camera; positive turns to the person's left
  double wallDistanceMetres = 3.8;    // along the floor, camera to the wall behind the person
  Status validate() const;            // the wall must stand at least 0.6 m behind the person
};

// Something standing between the camera and the person that is not the person: a table or a
// chair back hiding the legs, a pillar hiding one side. It is rendered into depth (and colour)
// and is never part of the truth. Placed on the floor, upright, its faces square to the
// camera's view along the floor.
struct Occluder {
  enum class Shape : std::uint8_t { Box, Cylinder };
  Shape shape = Shape::Box;
  double distanceMetres = 2.0;  // along the floor, camera to the occluder's centre
  double lateralMetres = 0.0;   // toward the camera's right
  double bottomMetres = 0.0;    // lower face above the floor (a chair back floats)
  double heightMetres = 0.75;
  double widthMetres = 1.0;    // box: across the view
  double depthMetres = 0.4;    // box: along the view
  double radiusMetres = 0.15;  // cylinder
  Status validate() const;
};

// The rigid map from the stage frame of BodyKinematics.h (origin on the floor under the
// person, x to the person's left, y up, z toward the camera) to the camera's optical frame,
// and the floor and wall planes in the optical frame.
struct StageGeometry {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Plane floor;
  Plane wall;

  static StageGeometry from(const CameraRig& camera, const StageLayout& stage);
  Eigen::Vector3d toCamera(const Eigen::Vector3d& stagePoint) const {
    return rotation * stagePoint + translation;
  }
  // The world's up direction in the optical frame (the floor normal).
  Eigen::Vector3d up() const { return floor.normal; }
  // An occluder as the renderer sees it, in the optical frame.
  Solid solidOf(const Occluder& occluder) const;

  // The camera's tilt: level camera frame (optical axes before the pitch) -> optical frame.
  Eigen::Matrix3d tilt = Eigen::Matrix3d::Identity();
  double cameraHeightMetres = 1.0;
};

}  // namespace segue
