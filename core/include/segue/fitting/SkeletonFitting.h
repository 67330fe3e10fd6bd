#pragma once
// A skeleton for every frame of a capture from its person clouds alone (docs/fitting.md): the
// person's build is calibrated, then each frame is fitted from the previous one; a frame whose
// fit explains its points badly is re-initialised from several standing poses (and the sensor
// skeleton, when there is one), and marked not tracked, with the reason, when nothing fits.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "segue/analysis/FitAccuracy.h"
#include "segue/capture/Capture.h"
#include "segue/capture/DepthFrame.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/fitting/ArticulatedFit.h"
#include "segue/fitting/CapsuleBody.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

struct SkeletonFittingOptions {
  ArticulatedFitOptions fit;
  // A frame with fewer person points is not tracked (a person half out of view, nobody there).
  int minimumPoints = 150;
  // Tracking is lost when the mean distance of the points to the body surface exceeds this, or
  // more than `lostOutsideFraction` of the body lies outside the person's silhouette.
  double lostSurfaceMetres = 0.035;
  double lostOutsideFraction = 0.2;
  // ... or more than this share of the points lies farther than fit.unexplainedMetres from it.
  double lostUnexplainedFraction = 0.03;
  // Build calibration: the first frames with a person (seconds of the capture).
  double calibrationSeconds = 1.0;
  int calibrationFrameLimit = 5;
  // Take bone lengths from the sensor skeleton when the capture has one (else from the
  // person's height in the calibration frames).
  bool bonesFromSensor = true;
  // The segmentation removes the floor with the points this close to it, so the soles are
  // missing from the person's points: added to the height they span.
  double floorBandMetres = 0.06;
  // Read each frame's depth (SkeletonFitInput::depth) so that a body part behind an occluder (a
  // table, a pillar) is not in free space and is not pulled into the visible silhouette
  // (ArticulatedFitOptions::occluderMarginMetres). Off by default: it helps behind occluders
  // (docs/fitting.md, section 5) but moved the fit on an open stage (stretching_arms, 0.031 ->
  // 0.035 m), for reasons not yet found.
  bool occludersFromDepth = false;
  // Edge of a silhouette cell in depth pixels; 0 picks one from the voxel leaf of the clouds.
  int silhouetteCellPixels = 0;
  double voxelLeafMetres = 0.02;  // of the person clouds, for the silhouette's cell size
  Status validate() const;
};

enum class FittedFrameStatus : std::uint8_t {
  Tracked,        // fitted from the previous frame
  Reinitialised,  // tracking was lost (or had not started) and a fresh start fitted
  NotTracked,     // no fit: see the reason
};
const char* toString(FittedFrameStatus status);

enum class NotTrackedReason : std::uint8_t {
  None,
  NoPoints,      // no person points in the frame
  TooFewPoints,  // fewer than minimumPoints
  PoorFit,       // even a fresh start left the points far from the body
};
const char* toString(NotTrackedReason reason);

struct FittedFrame {
  FittedFrameStatus status = FittedFrameStatus::NotTracked;
  NotTrackedReason reason = NotTrackedReason::None;
  double meanSurfaceMetres = 0.0;    // mean |point to body surface|; 0 when not fitted
  double outsideFraction = 0.0;      // share of the body outside the silhouette
  double unexplainedFraction = 0.0;  // share of the points far from the body
  int iterations = 0;
  std::int64_t points = 0;
};

struct SkeletonFitSummary {
  std::int64_t frames = 0;
  std::int64_t tracked = 0, reinitialised = 0, notTracked = 0;
  double meanSurfaceMetres = 0.0;  // over fitted frames
  double fitSeconds = 0.0;         // fitting alone (wall clock)
  double heightMetres = 0.0;       // the calibrated build
  double girth = 1.0;
  bool bonesFromSensor = false;
  double framesPerSecond() const;
};

struct SkeletonFit {
  SkeletonTrack
      track;  // role Fitted; frames not tracked hold the last fitted positions, NotTracked
  std::vector<FittedFrame> frames;
  SkeletonFitSummary summary;
  std::optional<CapsuleBody> body;
};

struct SkeletonFitInput {
  std::string captureName;
  std::span<const PointSetView> clouds;   // one per frame
  std::span<const double> timestamps;     // one per frame, seconds
  std::optional<Intrinsics> intrinsics;   // the depth camera's: enables the free-space term
  const SkeletonTrack* sensor = nullptr;  // optional: bone lengths and fresh starts
  // The floor the person stands on (n.x, n.y, n.z, d with n.p + d = 0, |n| = 1), when the
  // segmentation found one: the depth-only build is measured from it, not from the lowest
  // visible point, so that a person whose legs something hides is not taken for a short one.
  std::optional<Eigen::Vector4f> floor;
  // The depth frames the clouds were segmented from (frame f for cloud f), when at hand: with
  // SkeletonFittingOptions::occludersFromDepth, where something nearer than the person hides part
  // of the body, that part is not in free space.
  const DepthSource* depth = nullptr;
};

struct CalibratedBody {
  CapsuleBody body;
  bool bonesFromSensor = false;
  std::int64_t firstFrame = 0;  // the first frame that shows a person
};

// The person's build. Bones from the sensor skeleton when the input has one and the options
// allow it (a median over its samples: `sensorUsable` marks them as Rig::estimate's mask does;
// empty: every tracked or inferred joint), else from the height the first frames with a person
// span; then the height (without a sensor) and the girth that explain those frames best.
Result<CalibratedBody> calibrateBody(const SkeletonFitInput& input,
                                     const SkeletonFittingOptions& options,
                                     std::span<const std::uint8_t> sensorUsable = {});

Result<SkeletonFit> fitSkeletonTrack(const SkeletonFitInput& input,
                                     const SkeletonFittingOptions& options,
                                     const ProgressReporter& progress = {});

// Follows one person from frame to frame on a calibrated body: each frame is fitted from the
// previous fit, or from fresh starts (and the last pose moved onto the new points) where
// tracking was lost or has not started. What fitSkeletonTrack runs over a capture, and what a
// live fit runs as frames arrive. Not copyable: the fitter holds the body.
class SkeletonTracker {
 public:
  // `firstPoints`: the first frame that shows the person, where the joints start out; `floor`:
  // the one the person stands on, when known (its readings hide nothing of the body).
  SkeletonTracker(CapsuleBody body, const SkeletonFittingOptions& options, PointSetView firstPoints,
                  std::optional<Eigen::Vector4f> floor = std::nullopt);
  SkeletonTracker(const SkeletonTracker&) = delete;
  SkeletonTracker& operator=(const SkeletonTracker&) = delete;

  // Fits one frame's points; `sensor` (may be null) offers frame `sensorFrame` of a sensor
  // skeleton as one more fresh start; `depth` (may be null) is the frame the points came from.
  FittedFrame track(PointSetView points, const PersonSilhouette* silhouette,
                    const SkeletonTrack* sensor = nullptr, std::int64_t sensorFrame = 0,
                    const DepthFrame* depth = nullptr);
  // The joints of the last fit (held through frames not tracked).
  const std::vector<Eigen::Vector3f>& joints() const { return lastJoints_; }
  // Every joint Tracked after a fit, NotTracked after a frame that was not.
  const std::vector<TrackingState>& states(const FittedFrame& frame) const;
  const CapsuleBody& body() const { return *body_; }

 private:
  std::unique_ptr<CapsuleBody> body_;  // where the fitter points
  SkeletonFittingOptions options_;
  ArticulatedFitter fitter_;
  std::optional<LocalPose> previous_;  // the last fit's pose; none after a frame not tracked
  Eigen::Vector3f previousCentroid_ = Eigen::Vector3f::Zero();  // of the last fit's points
  std::vector<Eigen::Vector3f> lastJoints_;
  std::vector<TrackingState> tracked_, notTracked_;
  std::optional<Eigen::Vector4f> floor_;
};

// The poses a fit may start from when nothing is known: the body standing at the points'
// centroid with the arms at four heights (hanging, half raised, horizontal, overhead), one arm
// raised and the other hanging, and the hands together in front of the belly.
std::vector<LocalPose> freshStartPoses(const CapsuleBody& body, PointSetView points);

// A frame of a skeleton track (the sensor's) as a pose on the body's rig, when every joint of
// the frame has a position; nullopt otherwise, or when `track` is null or too short.
std::optional<LocalPose> sensorPose(const CapsuleBody& body, const SkeletonTrack* track,
                                    std::int64_t frame);

// The mean of a frame's points (the origin when there are none).
Eigen::Vector3f pointCentroid(PointSetView points);

// The silhouette of a frame's points with a cell size matching their voxel leaf.
PersonSilhouette silhouetteOf(PointSetView points, const Intrinsics& intrinsics,
                              const SkeletonFittingOptions& options);

}  // namespace segue
