#include "segue/capture/SkeletonTrack.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace segue {

const char* toString(TrackingState state) {
  switch (state) {
    case TrackingState::NotTracked:
      return "not tracked";
    case TrackingState::Inferred:
      return "inferred";
    case TrackingState::Tracked:
      return "tracked";
  }
  return "unknown";
}

const char* toString(TrackRole role) {
  switch (role) {
    case TrackRole::Sensor:
      return "sensor";
    case TrackRole::Reestimated:
      return "reestimated";
    case TrackRole::GroundTruth:
      return "truth";
    case TrackRole::Derived:
      return "derived";
    case TrackRole::Fitted:
      return "fitted";
  }
  return "derived";
}

std::optional<TrackRole> trackRoleFromString(std::string_view text) {
  for (TrackRole role : kTrackRoles) {
    if (text == toString(role)) return role;
  }
  return std::nullopt;
}

double TrackingStatistics::trackedFraction() const {
  const std::int64_t samples = tracked + inferred + notTracked;
  return samples == 0 ? 0.0 : static_cast<double>(tracked) / static_cast<double>(samples);
}

std::shared_ptr<const JointSet> sharedJointSet(const JointSet& builtIn) {
  return std::shared_ptr<const JointSet>(&builtIn, [](const JointSet*) {});
}

SkeletonTrack::SkeletonTrack(std::string name, TrackRole role,
                             std::shared_ptr<const JointSet> joints)
    : name_(std::move(name)), role_(role), joints_(std::move(joints)) {
  assert(joints_ && "a track needs a joint set");
}

SkeletonTrack SkeletonTrack::zeros(std::string name, TrackRole role,
                                   std::shared_ptr<const JointSet> joints, std::int64_t frameCount,
                                   double fps) {
  SkeletonTrack track(std::move(name), role, std::move(joints));
  const auto samples =
      static_cast<std::size_t>(frameCount) * static_cast<std::size_t>(track.jointCount());
  track.positions_.assign(samples, Eigen::Vector3f::Zero());
  track.states_.assign(samples, TrackingState::NotTracked);
  track.confidences_.assign(samples, 0.0F);
  track.timestamps_.resize(static_cast<std::size_t>(frameCount));
  for (std::int64_t f = 0; f < frameCount; ++f) {
    track.timestamps_[static_cast<std::size_t>(f)] = static_cast<double>(f) / fps;
  }
  return track;
}

void SkeletonTrack::appendFrame(double timestamp, std::span<const Eigen::Vector3f> positions,
                                std::span<const TrackingState> states,
                                std::span<const float> confidences) {
  const auto joints = static_cast<std::size_t>(jointCount());
  assert(positions.size() == joints && states.size() == joints && confidences.size() == joints);
  positions_.insert(positions_.end(), positions.begin(), positions.end());
  states_.insert(states_.end(), states.begin(), states.end());
  confidences_.insert(confidences_.end(), confidences.begin(), confidences.end());
  timestamps_.push_back(timestamp);
  (void)joints;
}

void SkeletonTrack::reserve(std::int64_t frames) {
  const auto samples = static_cast<std::size_t>(frames) * static_cast<std::size_t>(jointCount());
  positions_.reserve(samples);
  states_.reserve(samples);
  confidences_.reserve(samples);
  timestamps_.reserve(static_cast<std::size_t>(frames));
}

std::span<const Eigen::Vector3f> SkeletonTrack::positions(std::int64_t frame) const {
  assert(frame >= 0 && frame < frameCount());
  return {positions_.data() + offset(frame), static_cast<std::size_t>(jointCount())};
}
std::span<Eigen::Vector3f> SkeletonTrack::positions(std::int64_t frame) {
  assert(frame >= 0 && frame < frameCount());
  return {positions_.data() + offset(frame), static_cast<std::size_t>(jointCount())};
}
const Eigen::Vector3f& SkeletonTrack::position(std::int64_t frame, int joint) const {
  assert(joint >= 0 && joint < jointCount());
  return positions_[offset(frame) + static_cast<std::size_t>(joint)];
}
Eigen::Vector3f& SkeletonTrack::position(std::int64_t frame, int joint) {
  assert(joint >= 0 && joint < jointCount());
  return positions_[offset(frame) + static_cast<std::size_t>(joint)];
}
std::span<const TrackingState> SkeletonTrack::states(std::int64_t frame) const {
  return {states_.data() + offset(frame), static_cast<std::size_t>(jointCount())};
}
std::span<TrackingState> SkeletonTrack::states(std::int64_t frame) {
  return {states_.data() + offset(frame), static_cast<std::size_t>(jointCount())};
}
std::span<const float> SkeletonTrack::confidences(std::int64_t frame) const {
  return {confidences_.data() + offset(frame), static_cast<std::size_t>(jointCount())};
}
std::span<float> SkeletonTrack::confidences(std::int64_t frame) {
  return {confidences_.data() + offset(frame), static_cast<std::size_t>(jointCount())};
}

Status SkeletonTrack::validate() const {
  const Location here{.field = "track " + name_};
  for (std::int64_t f = 0; f < frameCount(); ++f) {
    const double t = timestamp(f);
    if (!std::isfinite(t)) {
      return Status(StatusCode::Malformed, "timestamp is not finite",
                    Location{.frame = f, .field = here.field});
    }
    if (f > 0 && !(t > timestamp(f - 1))) {
      return Status(StatusCode::Malformed,
                    "timestamps must increase: " + std::to_string(t) + " s after " +
                        std::to_string(timestamp(f - 1)) + " s",
                    Location{.frame = f, .field = here.field});
    }
    const auto framePositions = positions(f);
    const auto frameStates = states(f);
    const auto frameConfidences = confidences(f);
    for (int j = 0; j < jointCount(); ++j) {
      const auto& p = framePositions[static_cast<std::size_t>(j)];
      const bool present = frameStates[static_cast<std::size_t>(j)] != TrackingState::NotTracked;
      if (present && !p.allFinite()) {
        return Status(StatusCode::Malformed, "position is NaN or infinite",
                      Location{.frame = f, .field = "joint " + jointSet().joint(j).name});
      }
      const float c = frameConfidences[static_cast<std::size_t>(j)];
      if (!(c >= 0.0F && c <= 1.0F)) {
        return Status(StatusCode::Malformed, "confidence must lie in [0, 1]",
                      Location{.frame = f, .field = "joint " + jointSet().joint(j).name});
      }
    }
  }
  return Status::ok();
}

bool SkeletonTrack::hasSkeleton(std::int64_t frame) const {
  const auto frameStates = states(frame);
  return std::any_of(frameStates.begin(), frameStates.end(),
                     [](TrackingState state) { return state != TrackingState::NotTracked; });
}

std::int64_t SkeletonTrack::nextFrameWithSkeleton(std::int64_t from) const {
  const std::int64_t count = frameCount();
  for (std::int64_t step = 0; step < count; ++step) {
    const std::int64_t frame = (std::clamp<std::int64_t>(from, 0, count - 1) + step) % count;
    if (hasSkeleton(frame)) return frame;
  }
  return -1;
}

TrackingStatistics SkeletonTrack::statistics() const {
  TrackingStatistics stats;
  stats.frames = frameCount();
  for (std::int64_t f = 0; f < frameCount(); ++f) {
    bool allTracked = true;
    for (TrackingState state : states(f)) {
      switch (state) {
        case TrackingState::Tracked:
          ++stats.tracked;
          break;
        case TrackingState::Inferred:
          ++stats.inferred;
          allTracked = false;
          break;
        case TrackingState::NotTracked:
          ++stats.notTracked;
          allTracked = false;
          break;
      }
    }
    if (allTracked) ++stats.framesFullyTracked;
  }
  return stats;
}

}  // namespace segue
