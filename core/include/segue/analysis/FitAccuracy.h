#pragma once
// How well a skeleton explains a person's points (the motion-graph paper §3.1): the mean over the
// points of the distance to the nearest joint, or (an option) to the nearest bone segment. Works on
// points and joints only, so any segmentation can feed it.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "segue/capture/SkeletonTrack.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Status.h"

namespace segue {

// One frame's points as three parallel float arrays (structure of arrays), metres, camera
// optical frame. Non-owning: the caller keeps the storage alive.
struct PointSetView {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  std::size_t size = 0;
  // The segmentation of this frame was judged implausible (FrameSegmentation::Implausible): it
  // has no points, and the fit is undefined for that reason, not the skeleton's.
  bool implausibleSegmentation = false;
  bool empty() const { return size == 0; }
};

// Owning structure-of-arrays storage for one frame, convenient for tests and small callers.
struct PointSet {
  std::vector<float> x, y, z;
  static PointSet fromPoints(std::span<const Eigen::Vector3f> points);
  PointSetView view() const { return {x.data(), y.data(), z.data(), x.size()}; }
  std::size_t size() const { return x.size(); }
};

enum class FitMeasure : std::uint8_t {
  NearestJoint,  // the paper's measure
  NearestBone,   // distance to the nearest bone segment: no penalty for long limbs
};
const char* toString(FitMeasure measure);

struct FitOptions {
  FitMeasure measure = FitMeasure::NearestJoint;
  double thresholdMetres = parameter_defaults::kFitThreshold;  // a frame passes when its fit is at
                                                               // most this (paper: 0.1 m)
  Status validate() const;
};

// The joints a fit may use: tracked or inferred, with finite positions. Bones join two usable
// joints. Built once per skeleton, then evaluated against any number of point sets.
class SkeletonGeometry {
 public:
  // Joints whose state is NotTracked, or whose position is not finite, are left out.
  static SkeletonGeometry fromFrame(const JointSet& joints,
                                    std::span<const Eigen::Vector3f> positions,
                                    std::span<const TrackingState> states);
  // Every joint counts (an exemplar skeleton known to be complete), shifted by `offset`.
  static SkeletonGeometry fromPositions(const JointSet& joints,
                                        std::span<const Eigen::Vector3f> positions,
                                        const Eigen::Vector3f& offset = Eigen::Vector3f::Zero());

  int jointCount() const { return static_cast<int>(jointXyz_.size() / 3); }
  int boneCount() const { return static_cast<int>(boneStart_.size() / 3); }
  // A fit needs at least one joint (nearest joint) or one bone (nearest bone).
  bool usable(FitMeasure measure) const;

  // Interleaved x, y, z per usable joint.
  const std::vector<float>& jointXyz() const { return jointXyz_; }
  // Per bone: start point, direction (end - start) and 1 / |direction|^2 (0 for a zero-length
  // bone, which then acts as a point).
  const std::vector<float>& boneStart() const { return boneStart_; }
  const std::vector<float>& boneDirection() const { return boneDirection_; }
  const std::vector<float>& boneInverseLengthSquared() const { return boneInverseLengthSquared_; }

 private:
  std::vector<float> jointXyz_;
  std::vector<float> boneStart_;
  std::vector<float> boneDirection_;
  std::vector<float> boneInverseLengthSquared_;
};

// Sum over the points of the distance to the nearest joint (or bone). Evaluation stops once
// the running sum exceeds `abandonAbove` and returns that partial sum (already larger than
// the bound); otherwise the full sum. The arithmetic is the same whatever the bound, so a
// search that abandons and one that does not agree on every sum they both complete.
double fitDistanceSum(PointSetView points, const SkeletonGeometry& skeleton, FitMeasure measure,
                      double abandonAbove = std::numeric_limits<double>::infinity());

// Mean distance, or NaN when it is undefined: no points, or no usable joint (bone).
double fitDistance(PointSetView points, const SkeletonGeometry& skeleton, FitMeasure measure);

// Why a frame's fit could not be computed.
enum class FitProblem : std::uint8_t { None, NoPoints, NoUsableJoints, ImplausibleSegmentation };
const char* toString(FitProblem problem);

struct FrameFit {
  double distance = std::numeric_limits<double>::quiet_NaN();  // NaN unless problem == None
  FitProblem problem = FitProblem::None;
  bool passes(double thresholdMetres) const {
    return problem == FitProblem::None && distance <= thresholdMetres;
  }
};

// The fit of every frame of `track` against its point set (clouds.size() == frames).
Result<std::vector<FrameFit>> fitTrack(const SkeletonTrack& track,
                                       std::span<const PointSetView> clouds,
                                       const FitOptions& options);

// A capture's fits seen together, for choosing its threshold: how many pass a threshold, and a
// threshold suggested from the fits themselves. The suggestion is the median plus three robust
// standard deviations (1.4826 x the median absolute deviation): it passes the capture's typical
// fit, however far that is from the paper's 0.1 m (a body model or sensor that sits a few
// centimetres off everywhere), and fails the frames whose fit stands out from it. It assumes
// most frames are good; where most are not, no rule on the fits alone can tell.
struct FitDistribution {
  std::vector<double> sortedFits;  // the finite fits, ascending
  double median = std::numeric_limits<double>::quiet_NaN();
  double robustSpread = std::numeric_limits<double>::quiet_NaN();        // 1.4826 x MAD
  double suggestedThreshold = std::numeric_limits<double>::quiet_NaN();  // NaN: no fits

  std::int64_t frames() const { return static_cast<std::int64_t>(sortedFits.size()); }
  // The share of the fits above `threshold` (0 without fits).
  double shareAbove(double threshold) const;
};
// NaN and infinite fits (frames without points or joints) are left out.
FitDistribution describeFits(std::span<const double> fits);

// What a frame's fit (the paper's nearest-joint measure) is made of: for each joint, the points
// nearest to it and the sum of their distances. The fit is the sum of the sums over the number
// of points, so a joint far from its points, or one drawing points of another limb, stands out.
struct JointFitShare {
  int joint = -1;  // index in the joint set
  std::int64_t points = 0;
  double distanceSum = 0.0;  // metres
};
// One entry per joint a fit may use (tracked or inferred, finite), in joint order; empty
// without points or usable joints.
std::vector<JointFitShare> fitByJoint(PointSetView points, const JointSet& joints,
                                      std::span<const Eigen::Vector3f> positions,
                                      std::span<const TrackingState> states);

}  // namespace segue
