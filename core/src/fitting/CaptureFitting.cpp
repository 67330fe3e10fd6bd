#include "segue/fitting/CaptureFitting.h"

#include <vector>

#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"

namespace segue {

namespace {
Status inCapture(Status status, const Capture& capture) {
  return std::move(status.within(Location{.file = capture.name()}));
}
}  // namespace

Result<SegmentationSeeds> segmentationSeedsFor(const Capture& capture,
                                               const std::optional<Eigen::Vector3f>& seed,
                                               const PersonSegmenterOptions& options,
                                               const ProgressReporter& progress) {
  SegmentationSeeds seeds;
  seeds.sensor = capture.track(TrackRole::Sensor);
  if (seeds.sensor != nullptr && !seed) return seeds;
  Result<Eigen::Vector3f> first = seed ? Result<Eigen::Vector3f>(*seed) : centreSeed(capture);
  if (!first) return inCapture(first.status(), capture);
  auto followed = followPerson(capture, *first, options, progress);
  if (!followed) return inCapture(followed.status(), capture);
  seeds.followed = std::move(followed).value();
  seeds.firstSeed = *first;
  return seeds;
}

Result<SkeletonFit> fitPersonClouds(const Capture& capture, std::span<const PointSetView> clouds,
                                    const SkeletonFittingOptions& options,
                                    const ProgressReporter& progress) {
  if (!capture.hasDepth()) {
    return Status(StatusCode::InvalidArgument,
                  "capture has no depth frames: there is nothing to fit to",
                  Location{.file = capture.name()});
  }
  std::vector<double> timestamps(clouds.size());
  const SkeletonTrack* sensor = capture.track(TrackRole::Sensor);
  for (std::size_t f = 0; f < clouds.size(); ++f) {
    const auto frame = static_cast<std::int64_t>(f);
    timestamps[f] = sensor != nullptr && frame < sensor->frameCount()
                        ? sensor->timestamp(frame)
                        : static_cast<double>(f) / capture.fps();
  }
  const SkeletonFitInput input{capture.name(), clouds, timestamps, capture.intrinsics(), sensor};
  auto fit = fitSkeletonTrack(input, options, progress);
  if (!fit) return inCapture(fit.status(), capture);
  return fit;
}

Result<SkeletonFit> fitCapture(const Capture& capture, const PersonSegmenterOptions& segmentation,
                               const SkeletonFittingOptions& fitting,
                               const ProgressReporter& progress) {
  if (!capture.hasDepth()) return fitPersonClouds(capture, {}, fitting, progress);
  auto seeds = segmentationSeedsFor(capture, std::nullopt, segmentation, progress.stage(0.0, 0.2));
  if (!seeds) return seeds.status();
  auto clouds = segmentCapture(capture, seeds->track(), segmentation, progress.stage(0.2, 0.6));
  if (!clouds) return inCapture(clouds.status(), capture);
  const std::vector<PointSetView> views = pointSetViews(*clouds);
  SkeletonFittingOptions options = fitting;
  options.voxelLeafMetres = segmentation.voxelLeafMetres;
  return fitPersonClouds(capture, views, options, progress.stage(0.6, 1.0));
}

}  // namespace segue
