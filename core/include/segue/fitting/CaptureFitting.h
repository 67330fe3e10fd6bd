#pragma once
// A skeleton fitted to a whole capture's depth, from its frames alone: what `segue fit` and the
// workbench's record-then-fit share. The person is segmented with the sensor skeleton's seeds
// where the capture has one, else followed through the frames from a seed point.

#include <Eigen/Core>
#include <optional>
#include <span>

#include "segue/capture/Capture.h"
#include "segue/cloud/PersonCloudSequence.h"
#include "segue/cloud/PersonSegmenter.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

// The track that seeds the person's segmentation: the sensor skeleton, unless there is none or
// `seed` is given; then the person followed from `seed` (else from centreSeed(capture)).
struct SegmentationSeeds {
  const SkeletonTrack* sensor = nullptr;                // the capture's, when it has one
  std::optional<SkeletonTrack> followed;                // set when the person was followed
  Eigen::Vector3f firstSeed = Eigen::Vector3f::Zero();  // where following started
  // What seeds the segmentation: `followed` when set, else the sensor's.
  const SkeletonTrack& track() const { return followed ? *followed : *sensor; }
};
Result<SegmentationSeeds> segmentationSeedsFor(const Capture& capture,
                                               const std::optional<Eigen::Vector3f>& seed,
                                               const PersonSegmenterOptions& options,
                                               const ProgressReporter& progress = {});

// The floor the person stands on, as the segmentation finds it: the plane most of up to eight
// frames with a person (spread over the capture) agree on (consensusPlane), each frame's floor
// searched by the segmenter seeded at its person's centroid; none when too few agree (no floor
// in view, a capture without depth).
std::optional<Eigen::Vector4f> personFloor(const Capture& capture,
                                           std::span<const PointSetView> clouds,
                                           const PersonSegmenterOptions& options = {});

// Fits the skeleton to the person's points of every frame of `capture` (`clouds`: one per
// frame), timed by the sensor track's timestamps where there is one, else by the frame rate;
// the build is measured from the person's floor (personFloor, with the voxel leaf of
// `options`) when one is found.
Result<SkeletonFit> fitPersonClouds(const Capture& capture, std::span<const PointSetView> clouds,
                                    const SkeletonFittingOptions& options,
                                    const ProgressReporter& progress = {});

// Seeds, segmentation (no cache) and fit in one: for a capture just recorded.
Result<SkeletonFit> fitCapture(const Capture& capture, const PersonSegmenterOptions& segmentation,
                               const SkeletonFittingOptions& fitting,
                               const ProgressReporter& progress = {});

}  // namespace segue
