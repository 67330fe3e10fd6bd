#pragma once
// The person clouds of loaded captures, from the segmentation cache beside each capture
// (segmented and cached on first use), and the re-estimation inputs over them. Shared by
// reestimate, analyze and fit.

#include <chrono>
#include <cstdio>
#include <vector>

#include "CaptureInputs.h"
#include "segue/analysis/ExemplarReestimator.h"
#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"

namespace segue::cli {

struct PersonClouds {
  std::vector<PersonCloudSequence> sequences;    // by capture
  std::vector<std::vector<PointSetView>> views;  // by capture, by frame: into `sequences`
  double seconds = 0.0;                          // segmentation (or cache reading) time
  PersonClouds() = default;
  PersonClouds(const PersonClouds&) = delete;  // views point into sequences
  PersonClouds(PersonClouds&&) = default;
};

// One capture's person clouds, seeded by `seeds`: from the cache file its parameters name (the
// file also holds the capture's content, so changed frames are segmented again), else segmented
// and cached. Says on stderr which happened, unless `quiet`.
inline Result<PersonCloudSequence> loadPersonCloudSequence(
    const LoadedCapture& entry, const SkeletonTrack& seeds,
    const PersonSegmenterOptions& segmentation, bool useCache, bool quiet,
    const ProgressReporter& progress) {
  const Capture& capture = *entry.capture;
  const std::string key = segmentationKey(segmentation, seeds.name());
  const auto cacheFile = entry.folder.empty() || !useCache
                             ? std::filesystem::path()
                             : personCloudCachePath(entry.folder, key);
  bool fromCache = false;
  CaptureSegmentationStatistics stats;
  auto sequence =
      loadOrSegmentCapture(capture, seeds, segmentation, cacheFile, progress, &fromCache, &stats);
  if (!sequence) {
    Status status = sequence.status();
    return status.within(Location{.file = capture.name()});
  }
  if (!quiet) {
    if (fromCache) {
      std::fprintf(stderr, "%s: person clouds from %s\n", capture.name().c_str(),
                   cacheFile.string().c_str());
    } else {
      std::fprintf(stderr,
                   "%s: segmented %lld frames at %.1f ms/frame (%lld without a person, %lld of "
                   "them implausible; floor %s, wall %s)\n",
                   capture.name().c_str(), static_cast<long long>(stats.frames),
                   stats.millisecondsPerFrame, static_cast<long long>(stats.failedFrames),
                   static_cast<long long>(stats.implausibleFrames),
                   stats.captureFloor ? "one for the capture" : "per frame",
                   stats.captureWall ? "one for the capture" : "per frame");
      if (stats.unreadableFrames > 0) {
        std::fprintf(stderr, "%s: %lld depth frames could not be read and were skipped\n",
                     capture.name().c_str(), static_cast<long long>(stats.unreadableFrames));
      }
    }
  }
  return sequence;
}

// Every capture's person clouds, seeded by its sensor skeleton.
inline Result<PersonClouds> loadPersonClouds(const std::vector<LoadedCapture>& loaded,
                                             const PersonSegmenterOptions& segmentation,
                                             bool useCache, bool quiet,
                                             const ProgressReporter& progress) {
  PersonClouds clouds;
  const auto start = std::chrono::steady_clock::now();
  for (const LoadedCapture& entry : loaded) {
    const SkeletonTrack* sensor = entry.capture->track(TrackRole::Sensor);
    if (sensor == nullptr) {
      return Status(StatusCode::InvalidArgument,
                    "capture '" + entry.capture->name() + "' has no sensor skeleton track");
    }
    auto sequence =
        loadPersonCloudSequence(entry, *sensor, segmentation, useCache, quiet, progress);
    if (!sequence) return sequence.status();
    clouds.sequences.push_back(std::move(sequence).value());
  }
  clouds.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const PersonCloudSequence& sequence : clouds.sequences)
    clouds.views.push_back(pointSetViews(sequence));
  return clouds;
}

// Capture c's sensor track over clouds.views[c], with its ground truth when it has one.
inline std::vector<ReestimationInput> reestimationInputs(const std::vector<LoadedCapture>& loaded,
                                                         const PersonClouds& clouds) {
  std::vector<ReestimationInput> inputs;
  for (std::size_t c = 0; c < loaded.size(); ++c) {
    const Capture& capture = *loaded[c].capture;
    inputs.push_back({capture.name(), capture.track(TrackRole::Sensor), clouds.views[c],
                      capture.track(TrackRole::GroundTruth)});
  }
  return inputs;
}

}  // namespace segue::cli
