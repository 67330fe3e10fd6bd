#include "segue/cloud/CaptureSegmentation.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <sstream>

namespace segue {
namespace {

std::vector<Eigen::Vector3f> trackedJoints(const SkeletonTrack& track, std::int64_t frame) {
  std::vector<Eigen::Vector3f> joints;
  const auto positions = track.positions(frame);
  const auto states = track.states(frame);
  for (std::size_t j = 0; j < positions.size(); ++j) {
    if (states[j] != TrackingState::NotTracked && positions[j].allFinite()) {
      joints.push_back(positions[j]);
    }
  }
  return joints;
}

// FNV-1a: a stable short name for a key (std::hash may differ between libraries).
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace

std::string segmentationKey(const PersonSegmenterOptions& o, const std::string& seedTrack) {
  std::ostringstream key;
  key.precision(9);
  key << "segmenter=1;seed-track=" << seedTrack << ";depth=" << o.minDepthMetres << ".."
      << o.maxDepthMetres << ";stride=" << o.pixelStride << ";leaf=" << o.voxelLeafMetres
      << ";floor=" << o.removeFloor << ";wall=" << o.removeWall << ";up=" << o.up.x() << ","
      << o.up.y() << "," << o.up.z() << ";floor-tilt=" << o.floorMaxTiltDegrees
      << ";wall-tilt=" << o.wallMaxTiltDegrees << ";plane-band=" << o.planeDistanceMetres
      << ";plane-iterations=" << o.planeIterations << ";plane-share=" << o.minPlaneFraction
      << ";plane-points=" << o.minPlanePoints << ";plane-clearance=" << o.planeSeedClearanceMetres
      << ";cluster=" << o.clusterToleranceMetres << ";cluster-points=" << o.minClusterPoints
      << ";seed-distance=" << o.maxSeedDistanceMetres;
  return key.str();
}

Result<PersonCloudSequence> segmentCapture(const Capture& capture, const SkeletonTrack& seedTrack,
                                           const PersonSegmenterOptions& options,
                                           const ProgressReporter& progress,
                                           CaptureSegmentationStatistics* statistics) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (!capture.hasDepth()) {
    return Status(StatusCode::InvalidArgument,
                  "capture '" + capture.name() + "' has no depth stream");
  }
  const std::int64_t frames = capture.depthSource()->frameCount();
  if (seedTrack.frameCount() != frames) {
    return Status(StatusCode::InvalidArgument,
                  "track '" + seedTrack.name() + "' has " + std::to_string(seedTrack.frameCount()) +
                      " frames, the depth stream " + std::to_string(frames));
  }
  // The frame whose joints seed each frame (itself, or the last earlier one with joints).
  std::vector<std::int64_t> seedFrame(static_cast<std::size_t>(frames), -1);
  std::int64_t last = -1;
  for (std::int64_t f = 0; f < frames; ++f) {
    if (!trackedJoints(seedTrack, f).empty()) last = f;
    seedFrame[static_cast<std::size_t>(f)] = last;
  }
  const PersonSegmenter segmenter(options);
  PersonCloudSequence sequence;
  sequence.setKey(segmentationKey(options, seedTrack.name()));
  constexpr std::int64_t kBatch = 128;  // frames segmented in parallel before appending in order
  std::vector<std::vector<Eigen::Vector3f>> batchPoints(kBatch);
  std::vector<FrameSegmentation> batchOutcome(kBatch);
  std::int64_t failed = 0;
  const auto started = std::chrono::steady_clock::now();
  for (std::int64_t begin = 0; begin < frames; begin += kBatch) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "segmentation cancelled");
    const std::int64_t count = std::min(kBatch, frames - begin);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t i = 0; i < count; ++i) {
      const std::int64_t f = begin + i;
      auto& points = batchPoints[static_cast<std::size_t>(i)];
      auto& outcome = batchOutcome[static_cast<std::size_t>(i)];
      points.clear();
      const std::int64_t seedFrom = seedFrame[static_cast<std::size_t>(f)];
      if (seedFrom < 0) {
        outcome = FrameSegmentation::NoSeed;
        continue;
      }
      auto depth = capture.depthFrame(f);
      if (!depth) {
        outcome = FrameSegmentation::NoDepth;
        continue;
      }
      const auto seeds = trackedJoints(seedTrack, seedFrom);
      auto person = segmenter.run(**depth, seeds);
      if (!person) {
        outcome = FrameSegmentation::NoPerson;
        continue;
      }
      points = std::move(person->points);
      outcome = FrameSegmentation::Ok;
    }
    for (std::int64_t i = 0; i < count; ++i) {
      sequence.append(batchPoints[static_cast<std::size_t>(i)],
                      batchOutcome[static_cast<std::size_t>(i)]);
      if (batchOutcome[static_cast<std::size_t>(i)] != FrameSegmentation::Ok) ++failed;
    }
    progress.report(static_cast<double>(begin + count) / static_cast<double>(frames),
                    "segmented " + std::to_string(begin + count) + " of " + std::to_string(frames) +
                        " frames of " + capture.name());
  }
  if (statistics != nullptr) {
    statistics->frames = frames;
    statistics->failedFrames = failed;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
    statistics->millisecondsPerFrame = frames == 0 ? 0.0 : ms / static_cast<double>(frames);
  }
  return sequence;
}

std::filesystem::path personCloudCachePath(const std::filesystem::path& captureFolder,
                                           const std::string& key) {
  char name[64];
  std::snprintf(name, sizeof(name), "person-clouds-%016llx.bin",
                static_cast<unsigned long long>(fnv1a(key)));
  return captureFolder / "cache" / name;
}

Result<PersonCloudSequence> loadOrSegmentCapture(const Capture& capture,
                                                 const SkeletonTrack& seedTrack,
                                                 const PersonSegmenterOptions& options,
                                                 const std::filesystem::path& cacheFile,
                                                 const ProgressReporter& progress, bool* fromCache,
                                                 CaptureSegmentationStatistics* statistics) {
  const std::string key = segmentationKey(options, seedTrack.name());
  if (fromCache != nullptr) *fromCache = false;
  std::error_code error;
  if (!cacheFile.empty() && std::filesystem::exists(cacheFile, error)) {
    auto cached = readPersonCloudSequence(cacheFile);
    if (cached && cached->key() == key && cached->frameCount() == seedTrack.frameCount()) {
      if (fromCache != nullptr) *fromCache = true;
      return cached;
    }
  }
  auto sequence = segmentCapture(capture, seedTrack, options, progress, statistics);
  if (!sequence) return sequence;
  if (!cacheFile.empty()) {
    std::filesystem::create_directories(cacheFile.parent_path(), error);
    if (!error) (void)writePersonCloudSequence(*sequence, cacheFile);
  }
  return sequence;
}

}  // namespace segue
