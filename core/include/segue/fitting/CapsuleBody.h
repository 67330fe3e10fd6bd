#pragma once
// The body an articulated fit poses (docs/fitting.md): Segue's Rig for bone lengths and
// capsules for flesh. A capsule joins two points that are each a fixed blend of two joints, so
// that the torso's sides, the hand beyond the hand joint and the heel behind the ankle are
// covered by the same kind of primitive whose distance has a simple derivative.
//
// The layout is for the Kinect v1 20-joint set, the skeleton of every sensor capture Segue
// holds; other sets are refused by name.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "segue/skeleton/Rig.h"
#include "segue/util/Status.h"

namespace segue {

// (1 - t) p(first) + t p(second); t outside [0, 1] extrapolates along the two joints' line.
struct CapsuleEnd {
  int first = 0;
  int second = 0;
  float t = 0.0F;
  Eigen::Vector3f at(std::span<const Eigen::Vector3f> joints) const {
    return (1.0F - t) * joints[static_cast<std::size_t>(first)] +
           t * joints[static_cast<std::size_t>(second)];
  }
};

struct BodyCapsule {
  std::string name;
  CapsuleEnd a, b;
  float radius = 0.0F;
};

// Distance from a point to a capsule's axis segment, the axis parameter s in [0, 1] of the
// nearest axis point, and that point.
struct AxisProjection {
  float axisDistance = 0.0F;
  float s = 0.0F;
  Eigen::Vector3f nearest = Eigen::Vector3f::Zero();
};
AxisProjection projectOntoAxis(const Eigen::Vector3f& point, const Eigen::Vector3f& a,
                               const Eigen::Vector3f& b);

class CapsuleBody {
 public:
  // A body of the given standing height: bone lengths and flesh radii from anthropometric
  // segment ratios (the proportions of the synthetic person, segue/synth/BodyModel.h), in a
  // rest pose standing upright facing the camera with the arms hanging.
  static Result<CapsuleBody> fromHeight(double heightMetres, double girth = 1.0);
  // Bone lengths from `rig` (a Kinect v1 rig estimated from a sensor track); radii from the
  // standing height those bones imply.
  static Result<CapsuleBody> fromRig(Rig rig, double girth = 1.0);

  const Rig& rig() const { return rig_; }
  const std::vector<BodyCapsule>& capsules() const { return capsules_; }
  int capsuleCount() const { return static_cast<int>(capsules_.size()); }
  // Standing height implied by the bones (floor to the top of the head), metres.
  double height() const { return height_; }
  double girth() const { return girth_; }

  // The same body with every radius multiplied by `factor` (a per-person build).
  CapsuleBody withGirth(double girth) const;

  // Rest pose of the body, rotated so that it stands upright (up = -y) facing the camera, with
  // the hip centre at `root`.
  LocalPose standingPose(const Eigen::Vector3f& root) const;

 private:
  CapsuleBody(Rig rig, double height, double girth);
  void buildCapsules();

  Rig rig_;
  std::vector<BodyCapsule> capsules_;
  double height_ = 0.0;
  double girth_ = 1.0;
};

}  // namespace segue
