#pragma once
// Connection smoothing (the motion-graph paper §3.3): around each seam of a stitched track, n
// frames on each side are replaced by a spline through five control frames.
//
// For a seam between stitched frames k (last frame before it) and k + 1 (first after it), with
// n frames replaced on each side (frames k - n + 1 .. k + n), the five control points are
//   time k - n - 1 and k - n:  the two kept frames just before the replaced run,
//   time k + 1/2:              the midpoint of the two seam frames (k and k + 1),
//   time k + n + 1 and k + n + 2: the two kept frames just after the run.
// Two kept frames per side pin position and direction where the spline meets the raw motion;
// the midpoint splits the jump evenly between both sides, whichever clip is "right". Each joint
// coordinate follows a natural cubic spline over frame time through these points (C2 inside,
// passes through every control point). A segment between two seams gives each at most
// (length - 2) / 2 frames, so no seam's control frames lie in another's replaced run: the
// output still holds every control value the splines were fitted to.

#include <cstdint>
#include <span>
#include <vector>

#include "segue/capture/SkeletonTrack.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Status.h"

namespace segue {

// 3 frames a side at 30 fps replace 0.2 s around a seam: long enough to spread a jump of a few
// centimetres below the frame-to-frame motion, short enough to keep the motion's own detail
// (docs/motion-graph.md gives the measurements).
inline constexpr int kDefaultSmoothedFrames = parameter_defaults::kSmoothFrames;

struct ConnectionSmoothingOptions {
  int replacedFrames = kDefaultSmoothedFrames;  // n, replaced on each side; 0 turns smoothing off
  Status validate() const;
};

struct SeamSmoothing {
  std::int64_t seamFrame = 0;  // k: the last stitched frame before the seam
  // n actually used: less than asked where a segment is too short to hold the replaced run and
  // its two control frames (segments shared by two seams give each (length - 2) / 2); 0 when
  // no joint could be smoothed.
  int replacedEachSide = 0;
  int jointsSmoothed = 0;  // joints tracked in every control frame (the others keep raw values)
  bool operator==(const SeamSmoothing&) const = default;
};

// Replaces the frames around each seam of `track` in place. `seams` are the k of each seam,
// strictly increasing, each in 0 .. frames - 2. A joint that is not tracked (or not finite) in
// any control frame of a seam keeps its raw positions there. Tracking states are unchanged.
Result<std::vector<SeamSmoothing>> smoothConnections(SkeletonTrack& track,
                                                     std::span<const std::int64_t> seams,
                                                     const ConnectionSmoothingOptions& options);

// Natural cubic spline through (times[i], values[i]), i = 0..4, times strictly increasing,
// evaluated at t (times[0] <= t <= times[4]). The building block above, public for tests.
double naturalCubicSpline5(const double (&times)[5], const double (&values)[5], double t);

}  // namespace segue
