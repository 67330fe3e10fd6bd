#include "segue/fitting/LiveFitting.h"

#include <algorithm>

#include "segue/cloud/CaptureSegmentation.h"

namespace segue {
namespace {

Eigen::Vector3f centroid(const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points)
    sum += p.cast<double>();
  return (sum / static_cast<double>(std::max<std::size_t>(points.size(), 1))).cast<float>();
}

}  // namespace

Status LiveFittingOptions::validate() const {
  SEGUE_RETURN_IF_ERROR(segmentation.validate());
  SEGUE_RETURN_IF_ERROR(fitting.validate());
  if (seed && !seed->allFinite()) {
    return Status(StatusCode::InvalidArgument, "live fitting: the seed point must be finite");
  }
  return Status::ok();
}

LiveSkeletonFitter::LiveSkeletonFitter(const LiveFittingOptions& options)
    : options_(options), segmenter_(options.segmentation), seed_(options.seed) {
  options_.fitting.voxelLeafMetres = options.segmentation.voxelLeafMetres;
}

Result<std::unique_ptr<LiveSkeletonFitter>> LiveSkeletonFitter::create(
    const LiveFittingOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  return std::unique_ptr<LiveSkeletonFitter>(new LiveSkeletonFitter(options));
}

std::vector<Eigen::Vector3f> LiveSkeletonFitter::personPoints(const DepthFrame& frame) {
  if (!seed_) seed_ = centreSeed(frame);
  if (!seed_) return {};
  // Around the whole last fit while tracking (a raised arm stays the person's), else around
  // where the person was last seen.
  std::vector<Eigen::Vector3f> seeds;
  if (lastTracked_ && tracker_) seeds = tracker_->joints();
  if (seeds.empty()) seeds = standingColumn(*seed_);
  auto person = segmenter_.run(frame, seeds);
  if (person && !planesFixed_) {
    learnPlanes(person->statistics);
    // Fixed just now: this frame again, without the planes it found alone.
    if (planesFixed_) person = segmenter_.run(frame, standingColumn(*seed_));
  }
  if (!person || person->points.empty()) return {};
  return std::move(person->points);
}

// Before the first fit, once the floor is known: seeds up the vertical line through `seed`, from
// the floor to a standing person's shoulders. Hands held before the belly hide the pelvis and
// part the legs from the body in the cloud, and the segmenter joins a part only when seeds lie
// on it (as a skeleton's joints do while tracking).
std::vector<Eigen::Vector3f> LiveSkeletonFitter::standingColumn(const Eigen::Vector3f& seed) const {
  std::vector<Eigen::Vector3f> seeds{seed};
  const std::optional<Eigen::Vector4f>& known = segmenter_.options().knownFloor;
  if (!planesFixed_ || !known) return seeds;
  Eigen::Vector4f floor = *known / known->head<3>().norm();
  if (floor[3] < 0.0F) floor = -floor;  // the camera, at the origin, on the side above it
  const Eigen::Vector3f up = floor.head<3>();
  const Eigen::Vector3f onFloor = seed - (up.dot(seed) + floor[3]) * up;
  constexpr float kStepMetres = 0.15F, kTopMetres = 1.5F;
  for (float height = kStepMetres; height <= kTopMetres; height += kStepMetres)
    seeds.push_back(onFloor + height * up);
  return seeds;
}

void LiveSkeletonFitter::learnPlanes(const SegmentationStatistics& statistics) {
  // As a capture's segmentation does with frames spread over it: the floor and wall most of the
  // first frames agree on serve every later frame, so that one frame's search that misses the
  // wall cannot hand the wall to the person.
  ++planeFrames_;
  if (statistics.floorFound) floors_.push_back(statistics.floorPlane);
  if (statistics.wallFound) walls_.push_back(statistics.wallPlane);
  if (planeFrames_ < kPlaneFrames) return;
  PersonSegmenterOptions fixed = options_.segmentation;
  if (fixed.removeFloor && !fixed.knownFloor)
    fixed.knownFloor = consensusPlane(floors_, static_cast<std::size_t>(planeFrames_));
  if (fixed.removeWall && !fixed.knownWall)
    fixed.knownWall = consensusPlane(walls_, static_cast<std::size_t>(planeFrames_));
  segmenter_ = PersonSegmenter(fixed);
  planesFixed_ = true;
}

LiveFit LiveSkeletonFitter::notTracked(double timestamp, NotTrackedReason reason,
                                       std::int64_t points) const {
  LiveFit out;
  out.timestamp = timestamp;
  out.fit.status = FittedFrameStatus::NotTracked;
  out.fit.reason = reason;
  out.fit.points = points;
  const int joints = JointSet::kinectV1().size();
  out.joints = tracker_ ? tracker_->joints()
                        : std::vector<Eigen::Vector3f>(static_cast<std::size_t>(joints),
                                                       Eigen::Vector3f::Zero());
  out.states.assign(static_cast<std::size_t>(joints), TrackingState::NotTracked);
  return out;
}

Result<LiveFit> LiveSkeletonFitter::next(const DepthFrame& frame, double timestamp) {
  if (timestamp < lastTimestamp_) {
    return Status(StatusCode::InvalidArgument,
                  "live fitting: frame at " + std::to_string(timestamp) +
                      " s arrived after one at " + std::to_string(lastTimestamp_) + " s");
  }
  lastTimestamp_ = timestamp;
  if (!intrinsics_) intrinsics_ = frame.intrinsics();
  const std::vector<Eigen::Vector3f> points = personPoints(frame);
  const auto count = static_cast<std::int64_t>(points.size());
  const bool enough = count >= options_.fitting.minimumPoints;

  if (!tracker_) {
    // The build: measured on the first frames that show a person, as a capture's fit does.
    if (!enough) {
      return notTracked(timestamp,
                        count == 0 ? NotTrackedReason::NoPoints : NotTrackedReason::TooFewPoints,
                        count);
    }
    seed_ = centroid(points);
    if (!planesFixed_) {
      // A frame segmented before the floor and wall are fixed can keep a piece of either, or
      // lose part of the person to a plane found through them: the build waits for them.
      LiveFit waiting = notTracked(timestamp, NotTrackedReason::None, count);
      waiting.calibrating = true;
      return waiting;
    }
    calibrationClouds_.push_back(points);
    calibrationTimes_.push_back(timestamp);
    const bool complete =
        static_cast<int>(calibrationClouds_.size()) >= options_.fitting.calibrationFrameLimit ||
        timestamp - calibrationTimes_.front() >= options_.fitting.calibrationSeconds;
    if (!complete) {
      LiveFit waiting = notTracked(timestamp, NotTrackedReason::None, count);
      waiting.calibrating = true;
      return waiting;
    }
    std::vector<PointSet> sets;
    for (const auto& cloud : calibrationClouds_)
      sets.push_back(PointSet::fromPoints(cloud));
    std::vector<PointSetView> views;
    for (const PointSet& set : sets)
      views.push_back(set.view());
    SkeletonFittingOptions calibration = options_.fitting;
    calibration.bonesFromSensor = false;  // a stream has no sensor skeleton to size bones by
    // The floor the person stands on sizes the build: the one fixed for the stream, else the
    // one the frames so far agree on.
    const std::optional<Eigen::Vector4f> floor =
        planesFixed_ ? segmenter_.options().knownFloor
                     : consensusPlane(floors_, static_cast<std::size_t>(planeFrames_));
    const SkeletonFitInput input{"live", views, calibrationTimes_, intrinsics_, nullptr, floor};
    auto body = calibrateBody(input, calibration);
    calibrationClouds_.clear();
    calibrationTimes_.clear();
    if (!body) return body.status();
    tracker_ = std::make_unique<SkeletonTracker>(std::move(body->body), options_.fitting,
                                                 views.front(), floor);
  }

  const PointSet set = PointSet::fromPoints(points);
  const PersonSilhouette silhouette =
      enough ? silhouetteOf(set.view(), *intrinsics_, options_.fitting) : PersonSilhouette();
  LiveFit out;
  out.timestamp = timestamp;
  out.fit = tracker_->track(set.view(), &silhouette, nullptr, 0,
                            options_.fitting.occludersFromDepth ? &frame : nullptr);
  lastTracked_ = out.fit.status != FittedFrameStatus::NotTracked;
  // Only a fitted frame moves the seed: a cluster nothing fits (the floor, a wall) must not
  // draw the search away from the person.
  if (lastTracked_) seed_ = centroid(points);
  out.joints = tracker_->joints();
  out.states = tracker_->states(out.fit);
  return out;
}

}  // namespace segue
