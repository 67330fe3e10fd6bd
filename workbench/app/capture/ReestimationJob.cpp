#include "capture/ReestimationJob.h"

#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/cloud/PersonSegmenter.h"
#include "segue/fitting/ReestimationRefinement.h"

namespace segue::app {

std::shared_ptr<const PersonClouds> segmentCaptures(
    const std::vector<std::shared_ptr<const Capture>>& captures, const ProgressReporter& progress,
    Status& status) {
  auto clouds = std::make_shared<PersonClouds>(captures.size());
  const PersonSegmenterOptions options;
  for (std::size_t c = 0; c < captures.size(); ++c) {
    const Capture& capture = *captures[c];
    const SkeletonTrack* sensor = capture.track(TrackRole::Sensor);
    if (sensor == nullptr || !capture.hasDepth()) continue;
    // The same cache file the command line uses: segmenting is the slow part.
    const std::filesystem::path cacheFile =
        capture.sourcePath().empty()
            ? std::filesystem::path()
            : personCloudCachePath(capture.sourcePath(), segmentationKey(options, sensor->name()));
    const double from = static_cast<double>(c) / static_cast<double>(captures.size());
    const double to = static_cast<double>(c + 1) / static_cast<double>(captures.size());
    Result<PersonCloudSequence> sequence =
        loadOrSegmentCapture(capture, *sensor, options, cacheFile, progress.stage(from, to));
    if (!sequence) {
      status = sequence.status();
      status.within({.file = capture.name()});
      return nullptr;
    }
    (*clouds)[c] = std::make_shared<const PersonCloudSequence>(std::move(sequence).value());
    if (progress.cancelled()) {
      status = Status(StatusCode::Cancelled, "re-estimation cancelled");
      return nullptr;
    }
  }
  return clouds;
}

ReestimationOutcome runReestimation(const std::vector<std::shared_ptr<const Capture>>& captures,
                                    std::shared_ptr<const PersonClouds> clouds,
                                    const ExemplarReestimatorOptions& options, bool refine,
                                    const ProgressReporter& progress) {
  ReestimationOutcome outcome;
  outcome.options = options;
  outcome.refined = refine;
  outcome.captures.resize(captures.size());
  const bool segment = clouds == nullptr || clouds->size() != captures.size();
  if (segment) {
    clouds = segmentCaptures(captures, progress.stage(0.0, 0.8), outcome.status);
    if (!clouds) return outcome;
  }
  outcome.clouds = clouds;

  // Inputs for the captures that have clouds; views point into the kept sequences.
  std::vector<std::vector<PointSetView>> views;
  std::vector<ReestimationInput> inputs;
  std::vector<std::size_t> inputCapture;
  views.reserve(captures.size());
  for (std::size_t c = 0; c < captures.size(); ++c) {
    const PersonCloudSequence* sequence = (*clouds)[c].get();
    if (sequence == nullptr) continue;
    std::vector<PointSetView>& frameViews = views.emplace_back(pointSetViews(*sequence));
    const Capture& capture = *captures[c];
    inputs.push_back({capture.name(), capture.track(TrackRole::Sensor), frameViews,
                      capture.track(TrackRole::GroundTruth)});
    inputCapture.push_back(c);
  }
  if (inputs.empty()) {
    outcome.status = Status(StatusCode::InvalidArgument,
                            "no capture has both depth frames and a sensor skeleton");
    return outcome;
  }
  const double searched = refine ? (segment ? 0.85 : 0.2) : 1.0;
  Result<ReestimationResult> result =
      ExemplarReestimator(options).run(inputs, progress.stage(segment ? 0.8 : 0.0, searched));
  if (!result) {
    outcome.status = result.status();
    return outcome;
  }
  if (refine) {
    std::vector<std::optional<Intrinsics>> intrinsics;
    for (std::size_t c : inputCapture)
      intrinsics.push_back(captures[c]->intrinsics());
    auto refined =
        refineReestimation(inputs, intrinsics, {}, *result, progress.stage(searched, 1.0));
    if (!refined) {
      outcome.status = refined.status();
      return outcome;
    }
  }
  for (std::size_t k = 0; k < result->captures.size(); ++k) {
    outcome.captures[inputCapture[k]] =
        std::make_shared<const CaptureReestimation>(std::move(result->captures[k]));
  }
  return outcome;
}

}  // namespace segue::app
