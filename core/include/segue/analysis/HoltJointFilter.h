#pragma once
// The Kinect SDK's joint smoothing (TransformSmoothParameters): a Holt double-exponential
// filter per joint with jitter removal and a bound on how far the output may stray from the
// raw position. The baseline the paper's smoothness figure compares against (001 §4.1).

#include "segue/capture/SkeletonTrack.h"
#include "segue/util/Status.h"

namespace segue {

struct HoltJointFilter {
  // The SDK's defaults.
  float smoothing = 0.5F;            // [0, 1): weight of the forecast against the new sample
  float correction = 0.5F;           // [0, 1]: how fast the trend follows the data
  float prediction = 0.5F;           // >= 0: frames to forecast ahead
  float jitterRadius = 0.05F;        // metres: moves smaller than this are damped
  float maxDeviationRadius = 0.04F;  // metres: output stays this close to the raw sample

  Status validate() const;

  // Filters the track causally, frame by frame, as the SDK does live. A joint that is not
  // tracked (or not finite) restarts its filter and passes through unchanged; an inferred
  // joint is smoothed with twice the jitter and deviation radii, as in the SDK.
  // The result has role Derived and name `name`.
  Result<SkeletonTrack> run(const SkeletonTrack& track, std::string name = "holt") const;
};

}  // namespace segue
