#include "ReestimationTruth.h"

#include <cmath>

namespace segue {
namespace {

bool present(const SkeletonTrack& track, std::int64_t frame, int joint) {
  return track.states(frame)[static_cast<std::size_t>(joint)] != TrackingState::NotTracked &&
         track.position(frame, joint).allFinite();
}

struct ErrorAccumulator {
  std::vector<double> sum;
  std::vector<std::int64_t> count;
  explicit ErrorAccumulator(int joints)
      : sum(static_cast<std::size_t>(joints), 0.0), count(static_cast<std::size_t>(joints), 0) {}
  void add(int joint, double error) {
    sum[static_cast<std::size_t>(joint)] += error;
    ++count[static_cast<std::size_t>(joint)];
  }
  JointErrors finish() const {
    JointErrors errors;
    double total = 0.0;
    std::int64_t samples = 0;
    for (std::size_t j = 0; j < sum.size(); ++j) {
      errors.meanMetres.push_back(count[j] == 0 ? std::numeric_limits<double>::quiet_NaN()
                                                : sum[j] / static_cast<double>(count[j]));
      errors.samples.push_back(count[j]);
      total += sum[j];
      samples += count[j];
    }
    errors.overallMetres = samples == 0 ? std::numeric_limits<double>::quiet_NaN()
                                        : total / static_cast<double>(samples);
    return errors;
  }
};

}  // namespace

SkeletonTrack detail::buildReestimatedTrack(
    int capture, std::span<const ReestimationInput> inputs,
    std::span<const FrameReestimation> frames, bool align,
    const std::vector<std::vector<Eigen::Vector3f>>& centres) {
  const SkeletonTrack& sensor = *inputs[static_cast<std::size_t>(capture)].sensor;
  SkeletonTrack track("reestimated", TrackRole::Reestimated, sensor.jointSetPtr());
  track.reserve(sensor.frameCount());
  const auto joints = static_cast<std::size_t>(sensor.jointCount());
  std::vector<Eigen::Vector3f> positions(joints);
  std::vector<TrackingState> states(joints);
  std::vector<float> confidences(joints);
  for (std::int64_t f = 0; f < sensor.frameCount(); ++f) {
    const FrameReestimation& frame = frames[static_cast<std::size_t>(f)];
    const auto sourcePositions = sensor.positions(f);
    std::copy(sourcePositions.begin(), sourcePositions.end(), positions.begin());
    const auto sourceStates = sensor.states(f);
    std::copy(sourceStates.begin(), sourceStates.end(), states.begin());
    const auto sourceConfidences = sensor.confidences(f);
    std::copy(sourceConfidences.begin(), sourceConfidences.end(), confidences.begin());
    if (frame.status == FrameStatus::Reestimated) {
      const SkeletonTrack& from = *inputs[static_cast<std::size_t>(frame.exemplarCapture)].sensor;
      Eigen::Vector3f shift = Eigen::Vector3f::Zero();
      if (align) {
        shift = centres[static_cast<std::size_t>(capture)][static_cast<std::size_t>(f)] -
                centres[static_cast<std::size_t>(frame.exemplarCapture)]
                       [static_cast<std::size_t>(frame.exemplarFrame)];
      }
      for (std::size_t j = 0; j < joints; ++j) {
        positions[j] = from.positions(frame.exemplarFrame)[j] + shift;
        states[j] = from.states(frame.exemplarFrame)[j];
        confidences[j] = from.confidences(frame.exemplarFrame)[j];
      }
    } else if (frame.status == FrameStatus::Rejected) {
      std::fill(states.begin(), states.end(), TrackingState::NotTracked);
      std::fill(confidences.begin(), confidences.end(), 0.0F);
    }
    track.appendFrame(sensor.timestamp(f), positions, states, confidences);
  }
  return track;
}

TruthComparison compareWithTruth(const SkeletonTrack& sensor, const SkeletonTrack& reestimated,
                                 const SkeletonTrack& truth,
                                 std::span<const FrameReestimation> frames) {
  TruthComparison comparison;
  const int joints = sensor.jointCount();
  for (int j = 0; j < joints; ++j)
    comparison.jointNames.push_back(sensor.jointSet().joint(j).name);
  const JointMapping mapping = JointMapping::between(sensor.jointSet(), truth.jointSet());
  ErrorAccumulator sensorAccepted(joints), reestimatedAccepted(joints);
  ErrorAccumulator sensorChanged(joints), reestimatedChanged(joints);
  for (std::int64_t f = 0; f < sensor.frameCount(); ++f) {
    const FrameStatus status = frames[static_cast<std::size_t>(f)].status;
    if (status == FrameStatus::Rejected) continue;
    const bool changed = status == FrameStatus::Reestimated || status == FrameStatus::Refined;
    for (int j = 0; j < joints; ++j) {
      const int t = mapping.fromToTarget[static_cast<std::size_t>(j)];
      if (t < 0 || !present(truth, f, t)) continue;
      // Both tracks are measured on the same samples, so the two means compare like for like.
      if (!present(sensor, f, j) || !present(reestimated, f, j)) continue;
      const double sensorError = (sensor.position(f, j) - truth.position(f, t)).norm();
      const double reestimatedError = (reestimated.position(f, j) - truth.position(f, t)).norm();
      sensorAccepted.add(j, sensorError);
      reestimatedAccepted.add(j, reestimatedError);
      if (changed) {
        sensorChanged.add(j, sensorError);
        reestimatedChanged.add(j, reestimatedError);
      }
    }
  }
  comparison.sensorAccepted = sensorAccepted.finish();
  comparison.reestimatedAccepted = reestimatedAccepted.finish();
  comparison.sensorChanged = sensorChanged.finish();
  comparison.reestimatedChanged = reestimatedChanged.finish();
  return comparison;
}

}  // namespace segue
