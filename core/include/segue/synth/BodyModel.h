#pragma once
// The synthetic person: bone lengths from anthropometric segment ratios of the standing height
// (Winter 2009, after Drillis & Contini), flesh as capsules around limb bones and ellipsoids for
// head, chest, abdomen and pelvis. The skeleton is the Kinect v1 20-joint set (the papers'
// sensor); every joint sits on the axis of its flesh, not on the skin.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "segue/util/Status.h"

namespace segue {

// Indices of JointSet::kinectV1(), for code that addresses joints by meaning.
struct SynthJoint {
  enum : int {
    HipCenter = 0,
    Spine,
    ShoulderCenter,
    Head,
    ShoulderLeft,
    ElbowLeft,
    WristLeft,
    HandLeft,
    ShoulderRight,
    ElbowRight,
    WristRight,
    HandRight,
    HipLeft,
    KneeLeft,
    AnkleLeft,
    FootLeft,
    HipRight,
    KneeRight,
    AnkleRight,
    FootRight,
    Count
  };
};

struct BodyParameters {
  double heightMetres = 1.75;  // floor to the top of the head, standing
  double girth = 1.0;          // flesh radii relative to an average build
  Status validate() const;     // height 1.0-2.3 m, girth 0.6-1.8
};

enum class BodyPart : std::uint8_t {
  Head,
  Neck,
  Chest,
  Abdomen,
  Pelvis,
  Shoulders,
  UpperArmLeft,
  ForearmLeft,
  HandLeft,
  UpperArmRight,
  ForearmRight,
  HandRight,
  ThighLeft,
  ShankLeft,
  FootLeft,
  ThighRight,
  ShankRight,
  FootRight,
  Count
};
const char* toString(BodyPart part);
bool isTorso(BodyPart part);  // chest, abdomen, pelvis

// One piece of flesh. A capsule is the set of points within `radius` of segment a-b; an
// ellipsoid has its semi-axes `radii` along the unit columns of `axes` around `centre`.
struct BodyPrimitive {
  enum class Shape : std::uint8_t { Capsule, Ellipsoid };
  Shape shape = Shape::Capsule;
  BodyPart part = BodyPart::Head;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d radii = Eigen::Vector3d::Zero();

  static BodyPrimitive capsule(BodyPart part, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               double radius);
  static BodyPrimitive ellipsoid(BodyPart part, const Eigen::Vector3d& centre,
                                 const Eigen::Matrix3d& axes, const Eigen::Vector3d& radii);
  // Signed distance from a point to the surface: negative inside. Exact for capsules; for
  // ellipsoids the distance along the ray from the centre (exact on the surface, fine for
  // "is this point near the body" questions).
  double signedDistance(const Eigen::Vector3d& point) const;
  // Axis-aligned box holding the primitive.
  void bounds(Eigen::Vector3d& low, Eigen::Vector3d& high) const;
};

// Dimensions derived from BodyParameters. Offsets are in the body frame: x to the person's
// left, y up, z forward (the direction the person faces).
class BodyModel {
 public:
  static Result<BodyModel> create(const BodyParameters& parameters);

  const BodyParameters& parameters() const { return parameters_; }
  // Offset of a joint from its parent in the rest pose (arms hanging, legs straight).
  const Eigen::Vector3d& restOffset(int joint) const { return offsets_[index(joint)]; }
  // Length of the bone from the joint's parent to the joint (0 for the root).
  double boneLength(int joint) const;

  double hipCenterHeight() const { return hipCenterHeight_; }  // standing, knees soft
  double ankleHeight() const { return ankleHeight_; }
  double footRadius() const { return footRadius_; }
  double defaultStanceHalfWidth() const { return stanceHalfWidth_; }

  // How deep a joint sits under the skin a camera in front sees: used to pull sensor joints
  // toward the visible surface.
  double fleshDepth(int joint) const { return fleshDepth_[index(joint)]; }

  struct Flesh {
    double neck, shoulders, upperArm, forearm, hand, thigh, shank, foot;
    Eigen::Vector3d head, chest, abdomen, pelvis;  // semi-axes: lateral, vertical, depth
  };
  const Flesh& flesh() const { return flesh_; }

 private:
  static std::size_t index(int joint) { return static_cast<std::size_t>(joint); }

  BodyParameters parameters_;
  std::array<Eigen::Vector3d, SynthJoint::Count> offsets_{};
  std::array<double, SynthJoint::Count> fleshDepth_{};
  double hipCenterHeight_ = 0.0;
  double ankleHeight_ = 0.0;
  double footRadius_ = 0.0;
  double stanceHalfWidth_ = 0.0;
  Flesh flesh_{};
};

inline constexpr int kBodyPrimitiveCount = static_cast<int>(BodyPart::Count);

// The flesh of a body posed by `joints` (Kinect v1 order, any frame: the primitives come out in
// the same frame). Works for any skeleton of that set, so a sensor or re-estimated track can be
// drawn as the same character. `out` is resized to kBodyPrimitiveCount.
void bodyPrimitives(const BodyModel& body, std::span<const Eigen::Vector3f> joints,
                    std::vector<BodyPrimitive>& out);
void bodyPrimitives(const BodyModel& body, std::span<const Eigen::Vector3d> joints,
                    std::vector<BodyPrimitive>& out);

}  // namespace segue
