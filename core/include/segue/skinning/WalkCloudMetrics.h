#pragma once
// How good a walk's cloud animation is, as numbers (docs/cloud-animation.md): the seam jump (the
// mean point displacement between consecutive shown frames, nearest-neighbour based) at seams
// against the walk's own within-clip frames, and, on synthetic captures, the distance of every
// seam frame's cloud from the true surface of the body at the walk's smoothed true pose.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "segue/capture/DepthFrame.h"
#include "segue/skinning/WalkClouds.h"
#include "segue/synth/BodyModel.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

struct CloudDistance {
  double mean = 0.0;  // metres
  double p95 = 0.0;   // 95th percentile, metres
};

// Symmetric Chamfer distance: the nearest-neighbour distances from every point of a to b and
// from every point of b to a, pooled. Both sets must hold points.
Result<CloudDistance> chamferDistance(std::span<const Eigen::Vector3f> a,
                                      std::span<const Eigen::Vector3f> b);

// The truth at a walk frame (synthetic captures): the body at the walk's true pose, as its flesh
// and as the cloud the capture's camera would see of it.
struct TruthAt {
  std::vector<BodyPrimitive> body;
  std::vector<Eigen::Vector3f> cloud;
};
// Called from several threads at once.
using TruthSource = std::function<Result<TruthAt>(std::int64_t walkFrame)>;

// Mean distance of the points from the body's surface (the nearest primitive's, inside or out):
// unlike a Chamfer distance to a sampled cloud it has no floor from the sampling, so it shows
// how well posing put the points on the body.
double meanSurfaceDistance(std::span<const Eigen::Vector3f> points,
                           std::span<const BodyPrimitive> body);

struct SeamCloudMeasure {
  int seam = 0;
  std::int64_t frame = 0;  // last walk frame before the seam
  // The largest jump (mean nearest-neighbour distance, metres) between consecutive shown
  // frames from the frame before the seam's smoothed run to the frame after it.
  double jump = 0.0;
  double jumpAtSeam = 0.0;  // between frames `frame` and `frame` + 1 alone
  // Over the seam's shown frames (the smoothed run; the two frames either side of the seam when
  // smoothing is off): the mean of their Chamfer means and the largest 95th percentile against
  // the truth. NaN without truth.
  double truthMean = 0.0;
  double truthP95 = 0.0;
  double surfaceMean = 0.0;  // mean of the frames' meanSurfaceDistance, NaN without truth
  int framesMeasured = 0;
};

struct WalkCloudMeasures {
  std::vector<SeamCloudMeasure> seams;
  // Jumps between consecutive frames of one segment outside every seam's run: the clip's own
  // motion, what a seam's jump is judged against.
  std::vector<double> withinClipJumps;
  double withinClipMedian = 0.0;
  double withinClipP95 = 0.0;
  // Mean Chamfer mean of captured frames (outside seams) against their own truth: the floor set
  // by sensor noise and segmentation. NaN without truth.
  double capturedTruthMean = 0.0;
  double capturedSurfaceMean = 0.0;
  std::int64_t heldFrames = 0;
};

struct WalkCloudMeasureOptions {
  // Within-clip frame pairs measured: every `withinClipStride`-th (they are many and alike).
  int withinClipStride = 3;
  // Captured frames measured against their truth, at most this many (spread over the walk).
  int capturedTruthFrames = 24;
};

// Each measure renders the frames it reads where it reads them, in parallel, so memory holds a
// few frames a thread however long the walk. Cancelled through `progress`.
Result<WalkCloudMeasures> measureWalkClouds(const WalkCloudAnimation& animation,
                                            const TruthSource& truth,
                                            const WalkCloudMeasureOptions& options = {},
                                            const ProgressReporter& progress = {});

// Renders the synthetic body at any pose into the cloud segmentation would give: exact depth
// (no sensor noise), body only, down-sampled with the segmentation's voxel leaf.
class SyntheticBodyClouds {
 public:
  SyntheticBodyClouds(BodyModel body, Intrinsics intrinsics, double voxelLeafMetres);
  // `joints` in the camera frame, Kinect v1 order (20).
  Result<TruthAt> truthAt(std::span<const Eigen::Vector3f> joints) const;

 private:
  BodyModel body_;
  Intrinsics intrinsics_;
  double leaf_ = 0.02;
};

}  // namespace segue
