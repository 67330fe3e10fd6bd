#pragma once
// A skeleton with fixed bone lengths: positions <-> local joint rotations plus root translation.
// Blending local rotations on a Rig keeps every bone at its rest length, which blending joint
// positions does not (docs/animation.md, "Rig").
//
// Conventions:
// - Rest pose: every joint's global rotation is the identity, so a rest offset (the child's
//   position relative to its parent at rest) is expressed in the parent's frame and in the
//   world at once. Rig::estimate() puts the rest pose in a canonical T-pose facing the camera
//   (optical frame: up = -y, the person's left = +x, forward = -z) wherever the joint set's
//   landmarks say which bone is which, and takes the remaining bones' directions from a
//   reference frame of the data.
// - Forward kinematics (the BVH model): G(root) = R(root), p(root) = rootTranslation;
//   G(j) = G(parent) R(j), p(j) = p(parent) + G(parent) restOffset(j).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "segue/skeleton/JointSet.h"
#include "segue/util/Status.h"

namespace segue {

// One pose on a Rig: where the root is and every joint's rotation relative to its parent
// (the root's relative to the world).
struct LocalPose {
  Eigen::Vector3f rootTranslation = Eigen::Vector3f::Zero();
  std::vector<Eigen::Quaternionf> localRotations;

  // The rest pose of `jointCount` joints (identity rotations, root at the origin).
  static LocalPose identity(int jointCount);
  // Resizes to `jointCount` rotations; no allocation when already that size.
  void resize(int jointCount);
};

// How a joint's rotation is found from observed positions.
enum class RigJointSolve : std::uint8_t {
  Leaf,   // no children: keeps its parent's frame (local rotation identity)
  Swing,  // one child (or a degenerate frame): the shortest rotation that turns the bone, with
          // no twist relative to the parent's frame (the twist cue is the parent frame)
  Frame,  // several children: a full frame from a primary and a secondary direction
};

struct RigJointInfo {
  RigJointSolve solve = RigJointSolve::Leaf;
  int primaryChild = -1;  // Swing and Frame: the child whose direction is matched exactly
  // Frame: secondary direction = p(secondaryPlus) - p(secondaryMinus); secondaryMinus == the
  // joint itself means the direction to one child.
  int secondaryPlus = -1;
  int secondaryMinus = -1;
};

struct RigEstimateOptions {
  // Samples whose mask value is 0 do not count (e.g. a joint the sensor did not track).
  // A bone needs at least this many usable frames.
  std::int64_t minimumFrames = 1;
  // Put bones with known landmarks in the canonical T-pose; false takes every bone's rest
  // direction from the reference frame.
  bool canonicalRestPose = true;
};

class Rig {
 public:
  // A rig from explicit rest offsets (one per joint, parent frame; the root's is ignored and
  // stored as zero). Every offset must be finite.
  static Result<Rig> create(std::shared_ptr<const JointSet> joints,
                            std::vector<Eigen::Vector3f> restOffsets);

  // Estimates rest lengths (median over usable frames) and rest directions from a positional
  // track: `positions` is frame-major (frame f, joint j at f * jointCount + j), `usable` is
  // empty (every sample usable) or holds one value per sample: 0 unusable, and the highest
  // value in the mask the samples to use. Lower non-zero values are a fallback for a bone with
  // too few of those (a track's tracked joints as 2, inferred as 1: some data sets mark whole
  // bones inferred in nearly every frame).
  static constexpr std::uint8_t kPreferredSample = 2;
  static constexpr std::uint8_t kFallbackSample = 1;
  static Result<Rig> estimate(std::shared_ptr<const JointSet> joints,
                              std::span<const Eigen::Vector3f> positions,
                              std::span<const std::uint8_t> usable,
                              const RigEstimateOptions& options = {});

  const JointSet& jointSet() const { return *joints_; }
  const std::shared_ptr<const JointSet>& jointSetPtr() const { return joints_; }
  int jointCount() const { return joints_->size(); }
  std::span<const Eigen::Vector3f> restOffsets() const { return restOffsets_; }
  const Eigen::Vector3f& restOffset(int joint) const {
    return restOffsets_[static_cast<std::size_t>(joint)];
  }
  // Length of the bone from the joint's parent to the joint (0 for the root).
  float boneLength(int joint) const { return restOffset(joint).norm(); }
  const RigJointInfo& jointInfo(int joint) const { return info_[static_cast<std::size_t>(joint)]; }
  // Children of a joint in joint order.
  std::span<const int> children(int joint) const;

  // Positions of the rest pose with the root at `root`.
  void restPositions(std::span<Eigen::Vector3f> out,
                     const Eigen::Vector3f& root = Eigen::Vector3f::Zero()) const;

  // Observed positions (one per joint) -> local pose. `globalScratch` holds jointCount()
  // rotations (the global rotations, left there for callers that want them). The result
  // reproduces the positions exactly (up to rounding) when the bones have the rest lengths and
  // the children of each multi-child joint keep their rest arrangement.
  void toLocalPose(std::span<const Eigen::Vector3f> positions, LocalPose& out,
                   std::span<Eigen::Quaternionf> globalScratch) const;
  LocalPose toLocalPose(std::span<const Eigen::Vector3f> positions) const;

  // Forward kinematics with the rest bone lengths.
  void toPositions(const LocalPose& pose, std::span<Eigen::Vector3f> out,
                   std::span<Eigen::Quaternionf> globalScratch) const;
  std::vector<Eigen::Vector3f> toPositions(const LocalPose& pose) const;

  // Largest |bone length - rest length| over the bones of one set of positions, metres.
  float maxBoneLengthError(std::span<const Eigen::Vector3f> positions) const;

 private:
  Rig(std::shared_ptr<const JointSet> joints, std::vector<Eigen::Vector3f> restOffsets);
  void buildSolveInfo();

  std::shared_ptr<const JointSet> joints_;
  std::vector<Eigen::Vector3f> restOffsets_;
  std::vector<RigJointInfo> info_;
  std::vector<int> childStart_;  // children of j: childList_[childStart_[j] .. childStart_[j+1])
  std::vector<int> childList_;
};

// The orthonormal frame (columns) whose first axis is `primary` and whose second axis lies in
// the plane of `primary` and `secondary`. Returns false when either is zero or they are parallel.
bool orthonormalFrame(const Eigen::Vector3f& primary, const Eigen::Vector3f& secondary,
                      Eigen::Matrix3f& frame);

}  // namespace segue
