#pragma once
// Feature points of a skeleton track (the motion-graph paper eq. 2, after Krueger et al. 2010),
// laid out for fast pairwise distances: one contiguous float array per feature and axis.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "segue/capture/SkeletonTrack.h"
#include "segue/skeleton/JointSet.h"
#include "segue/util/Status.h"

namespace segue {

enum class FeatureFrame : std::uint8_t {
  // Positions minus the hip centre (Pelvis landmark, else the hips' midpoint): invariant to
  // where one stands.
  RootRelative,
  Camera,  // camera-frame positions as recorded
};

struct FeatureSpec {
  // Built by a function: an initializer-list member default trips GCC 12's -O2
  // -Wmaybe-uninitialized false positive.
  static std::vector<Anatomy> defaultJoints() {
    return {Anatomy::Head, Anatomy::HandLeft, Anatomy::HandRight, Anatomy::FootLeft,
            Anatomy::FootRight};
  }
  // Default: head, both hands, both feet (the motion-graph paper §3.2 names hands and head).
  std::vector<Anatomy> joints = defaultJoints();
  FeatureFrame frame = FeatureFrame::RootRelative;
  // The track's joint set must hold every listed landmark (and the hip centre for RootRelative).
  Status validate(const JointSet& joints) const;
  bool operator==(const FeatureSpec&) const = default;
  // "Head,HandLeft,HandRight,FootLeft,FootRight relative to the hip centre".
  std::string describe() const;
  // Landmark names as toString(Anatomy) writes them (what fromNames reads).
  std::vector<std::string> landmarkNames() const;
  // From landmark names (empty: the default five) and a frame name ("root" or "camera"), as
  // the command line and the session file give them; unknown names are an error naming them.
  static Result<FeatureSpec> fromNames(const std::vector<std::string>& landmarks,
                                       const std::string& frame);
};

const char* toString(FeatureFrame frame);

// frames x features x 3, structure of arrays: coordinate(k, axis)[frame].
// A frame in which any feature joint (or the hip centre, root-relative) is NotTracked or not finite
// is invalid: its coordinates are NaN, and every DistPose / DistMotion that touches it is NaN.
class PoseFeatures {
 public:
  // Fails when the spec does not fit the track's joint set, the track is empty, or no frame
  // has every feature joint tracked.
  static Result<PoseFeatures> extract(const SkeletonTrack& track, const FeatureSpec& spec);
  // Features stored before (a search index read back, a slice): `coordinates` laid out as
  // coordinate() reads them (features x 3 x frames), `valid` a 0/1 flag per frame. Sizes must
  // agree with the spec; invalid frames' coordinates become NaN.
  static Result<PoseFeatures> fromCoordinates(std::string name, const FeatureSpec& spec,
                                              std::int64_t frames, std::vector<float> coordinates,
                                              std::vector<std::uint8_t> valid);

  // The track's name, for messages (callers may name the clip better, e.g. by its capture).
  const std::string& name() const { return name_; }
  void setName(std::string name) { name_ = std::move(name); }
  std::int64_t frameCount() const { return frames_; }
  int featureCount() const { return features_; }
  const FeatureSpec& spec() const { return spec_; }
  // Feature frames whose joints were all tracked (or inferred).
  bool frameValid(std::int64_t frame) const { return valid_[static_cast<std::size_t>(frame)] != 0; }
  std::int64_t validFrameCount() const { return validCount_; }
  // Contiguous over frames.
  const float* coordinate(int feature, int axis) const {
    return data_.data() + (static_cast<std::size_t>(feature) * 3 + static_cast<std::size_t>(axis)) *
                              static_cast<std::size_t>(frames_);
  }

 private:
  std::string name_;
  std::int64_t frames_ = 0;
  int features_ = 0;
  FeatureSpec spec_;
  std::vector<float> data_;
  std::vector<std::uint8_t> valid_;
  std::int64_t validCount_ = 0;
};

// DistPose (eq. 2): sum over feature points of the Euclidean distance between frame i of `a`
// and frame j of `b`. Both must come from the same FeatureSpec.
float distPose(const PoseFeatures& a, std::int64_t i, const PoseFeatures& b, std::int64_t j);

// DistMotion (eq. 3): mean of DistPose(p + i, q + i) for i = 1 - N .. N (2N terms). Defined only
// where the whole window lies inside both clips: N - 1 <= p < frames(a) - N, same for q, and
// every frame of both windows is valid. NaN where not defined.
bool distMotionDefined(const PoseFeatures& a, std::int64_t p, const PoseFeatures& b, std::int64_t q,
                       int window);
float distMotion(const PoseFeatures& a, std::int64_t p, const PoseFeatures& b, std::int64_t q,
                 int window);

// Per frame p of `features`: 1 where a DistMotion window of `window` centred at p (frames
// p + 1 - N .. p + N) lies inside the clip and holds only valid frames, else 0.
std::vector<std::uint8_t> definedWindowCentres(const PoseFeatures& features, int window);

// Both clips usable for DistMotion with this window: same FeatureSpec, at least 2N frames each,
// window >= 1. The message names the clip and what is missing.
Status validateDistMotionInputs(const PoseFeatures& a, const PoseFeatures& b, int window);

}  // namespace segue
