#include "segue/analysis/HoltJointFilter.h"

#include <cmath>
#include <string>
#include <vector>

namespace segue {
namespace {

// What the filter remembers of one joint between frames.
struct JointHistory {
  Eigen::Vector3f raw = Eigen::Vector3f::Zero();
  Eigen::Vector3f filtered = Eigen::Vector3f::Zero();
  Eigen::Vector3f trend = Eigen::Vector3f::Zero();
  int frames = 0;  // frames since the last restart (only 0, 1 and "more" matter)
};

Eigen::Vector3f updateJoint(JointHistory& history, const Eigen::Vector3f& raw,
                            const HoltJointFilter& p, float jitterRadius, float maxDeviation) {
  Eigen::Vector3f filtered;
  Eigen::Vector3f trend;
  if (history.frames == 0) {
    // First sample: nothing to smooth against.
    filtered = raw;
    trend.setZero();
  } else if (history.frames == 1) {
    // Second sample: the mean of the two starts the level, their step starts the trend.
    filtered = (raw + history.raw) * 0.5F;
    trend = (filtered - history.filtered) * p.correction + history.trend * (1.0F - p.correction);
  } else {
    // Jitter removal: a small move is scaled down in proportion to its size.
    const float step = (raw - history.filtered).norm();
    Eigen::Vector3f input = raw;
    if (step <= jitterRadius) {
      const float blend = step / jitterRadius;
      input = raw * blend + history.filtered * (1.0F - blend);
    }
    // Holt's double exponential smoothing: level from the forecast and the sample, trend
    // from the change of level.
    filtered = input * (1.0F - p.smoothing) + (history.filtered + history.trend) * p.smoothing;
    trend = (filtered - history.filtered) * p.correction + history.trend * (1.0F - p.correction);
  }
  Eigen::Vector3f predicted = filtered + trend * p.prediction;
  // Never further than the deviation radius from what the sensor reported.
  const float deviation = (predicted - raw).norm();
  if (deviation > maxDeviation) {
    const float blend = maxDeviation / deviation;
    predicted = predicted * blend + raw * (1.0F - blend);
  }
  history.raw = raw;
  history.filtered = filtered;
  history.trend = trend;
  history.frames = std::min(history.frames + 1, 2);
  return predicted;
}

}  // namespace

Status HoltJointFilter::validate() const {
  auto bad = [](const std::string& what) { return Status(StatusCode::InvalidArgument, what); };
  if (!(smoothing >= 0.0F && smoothing < 1.0F)) return bad("smoothing must lie in [0, 1)");
  if (!(correction >= 0.0F && correction <= 1.0F)) return bad("correction must lie in [0, 1]");
  if (!(prediction >= 0.0F && std::isfinite(prediction))) return bad("prediction must be >= 0");
  // The SDK clamps the jitter radius to a tenth of a millimetre to avoid dividing by zero;
  // here a smaller one is refused instead of silently changed.
  if (!(jitterRadius >= 1.0e-4F && std::isfinite(jitterRadius))) {
    return bad("jitter radius must be at least 0.0001 m");
  }
  if (!(maxDeviationRadius > 0.0F && std::isfinite(maxDeviationRadius))) {
    return bad("max deviation radius must be positive");
  }
  return Status::ok();
}

Result<SkeletonTrack> HoltJointFilter::run(const SkeletonTrack& track, std::string name) const {
  SEGUE_RETURN_IF_ERROR(validate());
  SkeletonTrack out(std::move(name), TrackRole::Derived, track.jointSetPtr());
  out.reserve(track.frameCount());
  const auto joints = static_cast<std::size_t>(track.jointCount());
  std::vector<JointHistory> history(joints);
  std::vector<Eigen::Vector3f> positions(joints);
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    const auto raw = track.positions(f);
    const auto states = track.states(f);
    for (std::size_t j = 0; j < joints; ++j) {
      if (states[j] == TrackingState::NotTracked || !raw[j].allFinite()) {
        history[j].frames = 0;  // restart: the next sample starts afresh
        positions[j] = raw[j];
        continue;
      }
      const bool inferred = states[j] == TrackingState::Inferred;
      const float jitter = inferred ? 2.0F * jitterRadius : jitterRadius;
      const float deviation = inferred ? 2.0F * maxDeviationRadius : maxDeviationRadius;
      positions[j] = updateJoint(history[j], raw[j], *this, jitter, deviation);
    }
    out.appendFrame(track.timestamp(f), positions, states, track.confidences(f));
  }
  return out;
}

}  // namespace segue
