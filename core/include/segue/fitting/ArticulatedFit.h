#pragma once
// One frame's articulated fit (docs/fitting.md): the pose of a CapsuleBody that best explains
// the person's points, by Levenberg-Marquardt over the root translation and a rotation per
// joint that has children, with analytic Jacobians.
//
// Cost (each term a mean of squared metres, so that the weights compare like with like):
// - data: every point's distance to the body surface (its nearest capsule), Huber-robust, points
//   farther than `outlierMetres` from every capsule left out;
// - free space: sample points along every capsule axis must project inside the person's
//   silhouette (PersonSilhouette); outside, the camera saw past the body there, unless the
//   depth image shows something nearer there (an occluder: behind it, nothing was seen);
// - temporal: joints stay near the previous frame's;
// - joint limits: elbows and knees bend at most `hingeLimitDegrees`, the spine and the neck
//   base at most `spineLimitDegrees` from their rest.
//
// Parameters: x = (root translation, then for every joint with children in joint order, a
// rotation vector). A step rotates that joint's subtree about the joint, in the world frame.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "segue/analysis/FitAccuracy.h"
#include "segue/capture/DepthFrame.h"
#include "segue/fitting/CapsuleBody.h"
#include "segue/fitting/PersonSilhouette.h"
#include "segue/util/Status.h"

namespace segue {

struct ArticulatedFitOptions {
  int maxIterations = 25;
  double huberMetres = 0.015;  // the data term is quadratic up to this distance, then linear
  double outlierMetres = 0.5;  // points farther than this from every capsule do not count
  // A point farther than this from the surface is not explained by the pose (FitCost).
  double unexplainedMetres = 0.05;
  double freeSpaceWeight = 1.0;  // per axis sample, against the mean over points
  // An axis sample is hidden (not in free space) where the depth image reads a surface this much
  // nearer than its capsule's front (the axis less the radius) and than the person's nearest
  // point: beyond the depth noise, so that the body's own surface (where the segmentation dropped
  // it) does not hide the body, and only something between the camera and the person does.
  double occluderMarginMetres = 0.05;
  // A reading this close to the floor (FitFrameData::floor) is the floor: it hides nothing of a
  // body that stands on it (a foot below the floor is not hidden but impossible).
  double floorBandMetres = 0.06;
  int axisSamples = 3;           // per capsule, for the free-space term
  double temporalWeight = 0.02;  // per joint
  double jointLimitWeight = 1.0;
  double hingeLimitDegrees = 150.0;
  double spineLimitDegrees = 60.0;
  // Stop once an accepted step lowers the cost by less than this fraction.
  double relativeTolerance = 1e-4;
  Status validate() const;
};

// The terms of the cost at a pose, and how well the data are explained.
struct FitCost {
  double data = 0.0, freeSpace = 0.0, temporal = 0.0, jointLimits = 0.0;
  double total() const { return data + freeSpace + temporal + jointLimits; }
  std::int64_t inliers = 0;          // points within outlierMetres of the body
  double meanSurfaceMetres = 0.0;    // mean |distance to the surface| over the inliers
  double outsideFraction = 0.0;      // share of axis samples outside the silhouette by > 2 cm
                                     // (and not hidden behind a nearer surface)
  double unexplainedFraction = 0.0;  // share of points farther than unexplainedMetres
};

struct PoseFit {
  LocalPose pose;
  std::vector<Eigen::Vector3f> joints;  // forward kinematics of `pose`
  FitCost cost;
  int iterations = 0;
};

// What a fit works on. `silhouette` may be empty (no depth intrinsics): no free-space term.
// `previousJoints` empty: no temporal term. `depth` (may be null): the frame the points were
// segmented from, which tells where something nearer than the body hides it; `floor` (n, d with
// n.p + d = 0, |n| = 1), when known, is told apart from such occluders.
struct FitFrameData {
  PointSetView points;
  const PersonSilhouette* silhouette = nullptr;
  std::span<const Eigen::Vector3f> previousJoints;
  const DepthFrame* depth = nullptr;
  std::optional<Eigen::Vector4f> floor;
};

class ArticulatedFitter {
 public:
  ArticulatedFitter(const CapsuleBody& body, ArticulatedFitOptions options);

  const CapsuleBody& body() const { return *body_; }
  const ArticulatedFitOptions& options() const { return options_; }
  int parameterCount() const { return 3 + 3 * static_cast<int>(articulated_.size()); }

  // Levenberg-Marquardt from `start`. Deterministic: the same input gives the same pose.
  PoseFit fit(const LocalPose& start, const FitFrameData& data) const;
  // The cost of a pose without fitting it.
  FitCost evaluate(const LocalPose& pose, const FitFrameData& data) const;

  // The residuals (each term's weight folded in, no robust weighting) and their Jacobian with
  // respect to the parameters at `pose`, for tests against finite differences. The nearest
  // capsule of every point is chosen at `pose`.
  void linearise(const LocalPose& pose, const FitFrameData& data, Eigen::VectorXd& residuals,
                 Eigen::MatrixXd& jacobian) const;
  // The pose after a parameter step `delta` (parameterCount() values).
  LocalPose applyStep(const LocalPose& pose, const Eigen::VectorXd& delta) const;

 private:
  struct Workspace;
  // Residuals, robust weights and (when `jacobian` is non-null) the Jacobian, in a fixed row
  // order: points, axis samples, temporal, joint limits.
  FitCost linearisation(const LocalPose& pose, const FitFrameData& data, Workspace& work,
                        bool withJacobian) const;

  const CapsuleBody* body_;
  ArticulatedFitOptions options_;
  std::vector<int> articulated_;     // joints with children, in joint order
  std::vector<int> parameterOf_;     // joint -> index of its rotation among articulated_, or -1
  std::vector<int> limitedJoints_;   // joints with a rotation limit
  std::vector<float> limitRadians_;  // per limited joint
};

}  // namespace segue
