#pragma once
// Feature points of a skeleton track (paper 001 eq. 2, after Krueger et al. 2010), laid out
// for fast pairwise distances: one contiguous float array per feature and axis.

#include <cstdint>
#include <vector>

#include "segue/capture/SkeletonTrack.h"
#include "segue/skeleton/JointSet.h"
#include "segue/util/Status.h"

namespace segue {

enum class FeatureFrame : std::uint8_t {
  RootRelative,  // positions minus the hip centre (Pelvis landmark): invariant to where one stands
  Camera,        // camera-frame positions as recorded
};

struct FeatureSpec {
  // Default: head, both hands, both feet (paper 001 §3.2 names hands and head).
  std::vector<Anatomy> joints = {Anatomy::Head, Anatomy::HandLeft, Anatomy::HandRight,
                                 Anatomy::FootLeft, Anatomy::FootRight};
  FeatureFrame frame = FeatureFrame::RootRelative;
  // The track's joint set must hold every listed landmark (and Pelvis for RootRelative).
  Status validate(const JointSet& joints) const;
};

// frames x features x 3, structure of arrays: coordinate(k, axis)[frame].
class PoseFeatures {
 public:
  static Result<PoseFeatures> extract(const SkeletonTrack& track, const FeatureSpec& spec);

  std::int64_t frameCount() const { return frames_; }
  int featureCount() const { return features_; }
  const FeatureSpec& spec() const { return spec_; }
  // Contiguous over frames.
  const float* coordinate(int feature, int axis) const {
    return data_.data() + (static_cast<std::size_t>(feature) * 3 + static_cast<std::size_t>(axis)) *
                              static_cast<std::size_t>(frames_);
  }

 private:
  std::int64_t frames_ = 0;
  int features_ = 0;
  FeatureSpec spec_;
  std::vector<float> data_;
};

// DistPose (eq. 2): sum over feature points of the Euclidean distance between frame i of `a`
// and frame j of `b`. Both must come from the same FeatureSpec.
float distPose(const PoseFeatures& a, std::int64_t i, const PoseFeatures& b, std::int64_t j);

// DistMotion (eq. 3): mean of DistPose(p + i, q + i) for i = 1 - N .. N (2N terms). Defined only
// where the whole window lies inside both clips: N - 1 <= p < frames(a) - N, same for q.
bool distMotionDefined(const PoseFeatures& a, std::int64_t p, const PoseFeatures& b,
                       std::int64_t q, int window);
float distMotion(const PoseFeatures& a, std::int64_t p, const PoseFeatures& b, std::int64_t q,
                 int window);

}  // namespace segue
