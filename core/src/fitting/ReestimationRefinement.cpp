#include "segue/fitting/ReestimationRefinement.h"

#include <atomic>
#include <chrono>
#include <cmath>

namespace segue {
namespace {

// The sensor samples of the frames that passed on their own: the bones of the person as the
// paper trusts them (tracked joints preferred, inferred as a fallback).
std::vector<std::uint8_t> validSamples(const SkeletonTrack& sensor,
                                       std::span<const FrameReestimation> frames) {
  std::vector<std::uint8_t> usable;
  usable.reserve(sensor.allPositions().size());
  for (std::int64_t f = 0; f < sensor.frameCount(); ++f) {
    const FrameStatus status = frames[static_cast<std::size_t>(f)].status;
    const bool valid = status == FrameStatus::Valid || status == FrameStatus::Exemplar;
    for (TrackingState state : sensor.states(f)) {
      if (state == TrackingState::NotTracked) {
        usable.push_back(0);
      } else {
        usable.push_back(valid && state == TrackingState::Tracked ? Rig::kPreferredSample
                                                                  : Rig::kFallbackSample);
      }
    }
  }
  return usable;
}

}  // namespace

const char* toString(RefinementAcceptance acceptance) {
  switch (acceptance) {
    case RefinementAcceptance::BodyFit:
      return "body-fit";
    case RefinementAcceptance::PaperMeasure:
      return "paper";
  }
  return "body-fit";
}

Result<RefinementStatistics> refineReestimation(
    std::span<const ReestimationInput> inputs,
    std::span<const std::optional<Intrinsics>> intrinsics, const RefinementOptions& refinement,
    ReestimationResult& result, const ProgressReporter& progress) {
  const SkeletonFittingOptions& options = refinement.fitting;
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (inputs.size() != result.captures.size() || intrinsics.size() != inputs.size()) {
    return Status(StatusCode::InvalidArgument,
                  "refinement needs the re-estimation's inputs and one intrinsics entry each");
  }
  const auto start = std::chrono::steady_clock::now();
  RefinementStatistics statistics;
  const FitOptions paper{result.options.measure, result.options.thresholdMetres};
  for (std::size_t c = 0; c < inputs.size(); ++c) {
    const ReestimationInput& input = inputs[c];
    CaptureReestimation& capture = result.captures[c];
    if (input.sensor->jointSet() != JointSet::kinectV1()) {
      return Status(StatusCode::Unsupported,
                    input.captureName +
                        ": refinement fits the kinect_v1 body; this capture's "
                        "skeleton is '" +
                        input.sensor->jointSet().name() + "'");
    }
    std::vector<std::int64_t> todo;
    for (std::int64_t f = 0; f < static_cast<std::int64_t>(capture.frames.size()); ++f) {
      const FrameReestimation& frame = capture.frames[static_cast<std::size_t>(f)];
      const bool failing =
          frame.status == FrameStatus::Reestimated ||
          (frame.status == FrameStatus::Rejected && frame.reason != RejectReason::NoPoints &&
           frame.reason != RejectReason::ImplausibleSegmentation);
      if (failing &&
          static_cast<int>(input.clouds[static_cast<std::size_t>(f)].size) >= options.minimumPoints)
        todo.push_back(f);
    }
    statistics.attempted += static_cast<std::int64_t>(todo.size());
    if (todo.empty()) continue;

    const std::vector<std::uint8_t> usable = validSamples(*input.sensor, capture.frames);
    const SkeletonFitInput fitInput{input.captureName, input.clouds, input.sensor->timestamps(),
                                    intrinsics[c], input.sensor};
    auto calibrated = calibrateBody(fitInput, options, usable);
    if (!calibrated) {
      Status status = calibrated.status();
      return status.within(Location{.file = input.captureName});
    }
    const CapsuleBody& body = calibrated->body;
    const ArticulatedFitter fitter(body, options.fit);
    const JointSet& joints = input.sensor->jointSet();

    std::vector<std::optional<PoseFit>> fits(todo.size());
    std::atomic<bool> cancelled{false};
#pragma omp parallel for schedule(dynamic, 4)
    for (std::size_t t = 0; t < todo.size(); ++t) {
      if (cancelled.load(std::memory_order_relaxed)) continue;
      if (progress.cancelled()) {
        cancelled = true;
        continue;
      }
      const std::int64_t f = todo[t];
      const FrameReestimation& frame = capture.frames[static_cast<std::size_t>(f)];
      const PointSetView points = input.clouds[static_cast<std::size_t>(f)];
      // Starts: the best exemplar (moved onto this frame's points), the frame's own sensor
      // skeleton when complete; the standing starts only when neither explains the points.
      std::vector<LocalPose> starts;
      if (frame.exemplarCapture >= 0) {
        const ReestimationInput& from = inputs[static_cast<std::size_t>(frame.exemplarCapture)];
        std::vector<Eigen::Vector3f> positions(from.sensor->positions(frame.exemplarFrame).begin(),
                                               from.sensor->positions(frame.exemplarFrame).end());
        const Eigen::Vector3f shift =
            pointCentroid(points) -
            pointCentroid(from.clouds[static_cast<std::size_t>(frame.exemplarFrame)]);
        for (auto& p : positions)
          p += shift;
        starts.push_back(body.rig().toLocalPose(positions));
      }
      if (auto pose = sensorPose(body, input.sensor, f)) starts.push_back(*pose);
      const PersonSilhouette silhouette =
          intrinsics[c] ? silhouetteOf(points, *intrinsics[c], options) : PersonSilhouette();
      const FitFrameData data{points, &silhouette, {}};
      std::optional<PoseFit> best;
      auto consider = [&](const LocalPose& from) {
        PoseFit fit = fitter.fit(from, data);
        if (!best || fit.cost.total() < best->cost.total()) best = std::move(fit);
      };
      for (const LocalPose& from : starts)
        consider(from);
      const auto explains = [&](const FitCost& cost) {
        return cost.meanSurfaceMetres <= options.lostSurfaceMetres &&
               cost.outsideFraction <= options.lostOutsideFraction &&
               cost.unexplainedFraction <= options.lostUnexplainedFraction;
      };
      if (!best || !explains(best->cost)) {
        for (const LocalPose& from : freshStartPoses(body, points))
          consider(from);
      }
      if (best && explains(best->cost)) fits[t] = std::move(best);
    }
    if (cancelled) return Status(StatusCode::Cancelled, "refinement cancelled");

    for (std::size_t t = 0; t < todo.size(); ++t) {
      if (!fits[t]) continue;
      const std::int64_t f = todo[t];
      const PointSetView points = input.clouds[static_cast<std::size_t>(f)];
      const double distance = fitDistance(
          points, SkeletonGeometry::fromPositions(joints, fits[t]->joints), paper.measure);
      if (refinement.acceptance == RefinementAcceptance::PaperMeasure &&
          !(distance <= paper.thresholdMetres))
        continue;
      FrameReestimation& frame = capture.frames[static_cast<std::size_t>(f)];
      if (frame.status == FrameStatus::Rejected) ++statistics.rescued;
      frame.status = FrameStatus::Refined;
      frame.reason = RejectReason::None;
      frame.fitAfter = distance;
      auto positions = capture.track.positions(f);
      std::copy(fits[t]->joints.begin(), fits[t]->joints.end(), positions.begin());
      for (TrackingState& state : capture.track.states(f))
        state = TrackingState::Tracked;
      for (float& confidence : capture.track.confidences(f))
        confidence = 1.0F;
      ++statistics.refined;
    }
    capture.summary = summariseReestimation(capture.frames, capture.summary.exemplarCandidates);
    if (input.truth != nullptr)
      capture.truth = compareWithTruth(*input.sensor, capture.track, *input.truth, capture.frames);
    progress.report(static_cast<double>(c + 1) / static_cast<double>(inputs.size()),
                    "refined " + input.captureName);
  }
  statistics.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return statistics;
}

}  // namespace segue
