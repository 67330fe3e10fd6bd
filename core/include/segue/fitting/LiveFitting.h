#pragma once
// A skeleton fitted to depth frames as they arrive (a live device without a skeleton tracker, a
// recording replayed as a stream; docs/fitting.md): each frame's person is segmented around the
// last fit (around the seed point before the first), with the floor and wall the first frames
// agree on once they have been seen, the body's build is calibrated on the first
// frames that show a person, and from then on each frame is tracked from the previous one by
// the same SkeletonTracker a whole capture's fit runs. No look-ahead: a frame's fit depends only
// on it and the frames before it.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "segue/capture/DepthFrame.h"
#include "segue/cloud/PersonSegmenter.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/util/Status.h"

namespace segue {

struct LiveFittingOptions {
  PersonSegmenterOptions segmentation;
  SkeletonFittingOptions fitting;  // its calibration settings size the first frames' wait
  // Where the person stands when the stream starts (camera frame, metres); none: the median
  // depth at the middle of the first frame.
  std::optional<Eigen::Vector3f> seed;
  Status validate() const;
};

struct LiveFit {
  double timestamp = 0.0;
  FittedFrame fit;                      // NotTracked while calibrating, with reason None
  bool calibrating = false;             // the build is still being measured on the first frames
  std::vector<Eigen::Vector3f> joints;  // Kinect v1 order; the last fit's while not tracked
  std::vector<TrackingState> states;    // all Tracked, or all NotTracked
};

class LiveSkeletonFitter {
 public:
  // Frames whose floor and wall are pooled before fixing them; the build is measured after.
  static constexpr int kPlaneFrames = 10;

  static Result<std::unique_ptr<LiveSkeletonFitter>> create(const LiveFittingOptions& options);

  // Fits the next frame of the stream (timestamps must not go back). An error only for a bad
  // frame (timestamps out of order); a frame without a person is a NotTracked fit.
  Result<LiveFit> next(const DepthFrame& frame, double timestamp);

  bool calibrated() const { return tracker_ != nullptr; }
  const CapsuleBody* body() const { return tracker_ ? &tracker_->body() : nullptr; }

 private:
  explicit LiveSkeletonFitter(const LiveFittingOptions& options);
  // The person's points of `frame`, segmented around the last fit or the seed.
  std::vector<Eigen::Vector3f> personPoints(const DepthFrame& frame);
  std::vector<Eigen::Vector3f> standingColumn(const Eigen::Vector3f& seed) const;
  LiveFit notTracked(double timestamp, NotTrackedReason reason, std::int64_t points) const;
  void learnPlanes(const SegmentationStatistics& statistics);

  LiveFittingOptions options_;
  PersonSegmenter segmenter_;
  std::optional<Eigen::Vector3f> seed_;
  std::unique_ptr<SkeletonTracker> tracker_;
  bool lastTracked_ = false;
  double lastTimestamp_ = -1e300;
  // The first frames with a person, held for the calibration.
  std::vector<std::vector<Eigen::Vector3f>> calibrationClouds_;
  std::vector<double> calibrationTimes_;
  std::optional<Intrinsics> intrinsics_;
  int planeFrames_ = 0;
  bool planesFixed_ = false;
  std::vector<Eigen::Vector4f> floors_, walls_;
};

}  // namespace segue
