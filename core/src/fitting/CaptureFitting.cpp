#include "segue/fitting/CaptureFitting.h"

#include <algorithm>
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

std::optional<Eigen::Vector4f> personFloor(const Capture& capture,
                                           std::span<const PointSetView> clouds,
                                           const PersonSegmenterOptions& options) {
  if (!capture.hasDepth()) return std::nullopt;
  std::vector<std::int64_t> withPerson;
  for (std::size_t f = 0; f < clouds.size(); ++f)
    if (!clouds[f].empty()) withPerson.push_back(static_cast<std::int64_t>(f));
  constexpr std::size_t kSamples = 12;
  std::vector<std::int64_t> samples;
  for (std::size_t k = 0; k < kSamples && !withPerson.empty(); ++k) {
    const std::int64_t f = withPerson[(2 * k + 1) * withPerson.size() / (2 * kSamples)];
    if (samples.empty() || samples.back() != f) samples.push_back(f);
  }
  // RANSAC draws three points at a time: where a wall fills most of the image and a table hides
  // much of the floor, the floor may be a tenth of the points, and 200 draws miss it about as
  // often as they find it (a chance plane through the floor and the table wins instead). Every
  // other pixel holds enough of the floor to place it, and 2,000 draws find a tenth-of-the-points
  // plane 19 times in 20.
  PersonSegmenterOptions search = options;
  search.removeFloor = true;
  search.knownFloor.reset();
  search.pixelStride = std::max(search.pixelStride, 2);
  search.planeIterations = std::max(search.planeIterations, 2000);
  const PersonSegmenter segmenter(search);
  std::vector<std::optional<Eigen::Vector4f>> found(samples.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t i = 0; i < samples.size(); ++i) {
    auto depth = capture.depthFrame(samples[i]);
    if (!depth) continue;
    const Eigen::Vector3f seed = pointCentroid(clouds[static_cast<std::size_t>(samples[i])]);
    auto person = segmenter.run(**depth, std::span(&seed, 1));
    if (person && person->statistics.floorFound) found[i] = person->statistics.floorPlane;
  }
  std::vector<Eigen::Vector4f> floors;
  for (const auto& plane : found)
    if (plane) floors.push_back(*plane);
  return consensusPlane(std::move(floors), samples.size());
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
  PersonSegmenterOptions segmentation;
  segmentation.voxelLeafMetres = options.voxelLeafMetres;
  const SkeletonFitInput input{
      capture.name(),       clouds, timestamps,
      capture.intrinsics(), sensor, personFloor(capture, clouds, segmentation),
      capture.depthSource()};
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
