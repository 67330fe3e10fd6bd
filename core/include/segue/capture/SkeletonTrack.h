#pragma once
// One skeleton stream of a capture: frames x joints positions with per-joint tracking state.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "segue/skeleton/JointSet.h"
#include "segue/util/Status.h"

namespace segue {

// Ordered by reliability, as the Kinect SDK reports it.
enum class TrackingState : std::uint8_t { NotTracked = 0, Inferred = 1, Tracked = 2 };
const char* toString(TrackingState state);

// What a track is, so tools know which to compare against which.
enum class TrackRole : std::uint8_t {
  Sensor,       // what the sensor's tracker reported
  Reestimated,  // Segue's exemplar re-estimation of the sensor track
  GroundTruth,  // known truth (synthetic captures)
  Derived,      // anything else computed (filtered, stitched)
  Fitted,       // an articulated body fitted to the person's points (segue/fitting)
};
// Every role, in enum order: code that keeps something per role sizes and walks it by these.
inline constexpr std::array<TrackRole, 5> kTrackRoles = {TrackRole::Sensor, TrackRole::Reestimated,
                                                         TrackRole::GroundTruth, TrackRole::Derived,
                                                         TrackRole::Fitted};
const char* toString(TrackRole role);
std::optional<TrackRole> trackRoleFromString(std::string_view text);

struct TrackingStatistics {
  std::int64_t frames = 0;
  std::int64_t tracked = 0;     // joint samples
  std::int64_t inferred = 0;    // joint samples
  std::int64_t notTracked = 0;  // joint samples
  std::int64_t framesFullyTracked = 0;
  double trackedFraction() const;
};

// Positions are metres in the depth camera's optical frame (+x right, +y down, +z forward).
// Storage is frame-major: sample (frame f, joint j) is at f * jointCount + j.
class SkeletonTrack {
 public:
  SkeletonTrack(std::string name, TrackRole role, std::shared_ptr<const JointSet> joints);

  // A track of `frameCount` frames at `fps`, timestamps f / fps, all joints NotTracked at 0.
  static SkeletonTrack zeros(std::string name, TrackRole role,
                             std::shared_ptr<const JointSet> joints, std::int64_t frameCount,
                             double fps);

  const std::string& name() const { return name_; }
  void setName(std::string name) { name_ = std::move(name); }
  TrackRole role() const { return role_; }
  const JointSet& jointSet() const { return *joints_; }
  const std::shared_ptr<const JointSet>& jointSetPtr() const { return joints_; }
  int jointCount() const { return joints_->size(); }
  std::int64_t frameCount() const { return static_cast<std::int64_t>(timestamps_.size()); }
  bool empty() const { return timestamps_.empty(); }

  // Appends one frame; spans must hold jointCount() entries each (asserted).
  void appendFrame(double timestamp, std::span<const Eigen::Vector3f> positions,
                   std::span<const TrackingState> states, std::span<const float> confidences);
  void reserve(std::int64_t frames);

  std::span<const Eigen::Vector3f> positions(std::int64_t frame) const;
  std::span<Eigen::Vector3f> positions(std::int64_t frame);
  const Eigen::Vector3f& position(std::int64_t frame, int joint) const;
  Eigen::Vector3f& position(std::int64_t frame, int joint);
  std::span<const TrackingState> states(std::int64_t frame) const;
  std::span<TrackingState> states(std::int64_t frame);
  std::span<const float> confidences(std::int64_t frame) const;
  // Whether any joint of the frame has a position (tracked or inferred).
  bool hasSkeleton(std::int64_t frame) const;
  // The first frame at or after `from` (then, wrapping, before it) with a skeleton; -1 if none.
  std::int64_t nextFrameWithSkeleton(std::int64_t from = 0) const;
  std::span<float> confidences(std::int64_t frame);
  double timestamp(std::int64_t frame) const {
    return timestamps_[static_cast<std::size_t>(frame)];
  }
  const std::vector<double>& timestamps() const { return timestamps_; }
  std::vector<double>& timestamps() { return timestamps_; }

  // All samples, frame-major.
  const std::vector<Eigen::Vector3f>& allPositions() const { return positions_; }

  // Invariants a reader must establish: finite positions for every tracked or inferred joint,
  // confidences in [0, 1], timestamps finite and strictly increasing.
  Status validate() const;
  TrackingStatistics statistics() const;

 private:
  std::size_t offset(std::int64_t frame) const {
    return static_cast<std::size_t>(frame) * static_cast<std::size_t>(jointCount());
  }

  std::string name_;
  TrackRole role_;
  std::shared_ptr<const JointSet> joints_;
  std::vector<Eigen::Vector3f> positions_;
  std::vector<TrackingState> states_;
  std::vector<float> confidences_;
  std::vector<double> timestamps_;
};

// Shares a built-in joint set (no copy; the built-ins live for the program).
std::shared_ptr<const JointSet> sharedJointSet(const JointSet& builtIn);

}  // namespace segue
