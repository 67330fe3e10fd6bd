#pragma once
// Segments every frame of a capture (in parallel, in batches so memory stays bounded) and
// caches the result beside the capture, keyed by the parameters.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "segue/capture/Capture.h"
#include "segue/cloud/PersonCloudSequence.h"
#include "segue/cloud/PersonSegmenter.h"
#include "segue/util/Progress.h"

namespace segue {

// The points a frame's segmentation is seeded with: the track's joints there that are tracked or
// inferred and finite (empty where the frame has none).
std::vector<Eigen::Vector3f> segmentationSeeds(const SkeletonTrack& track, std::int64_t frame);

// The text that identifies what produced a sequence: every segmentation parameter and the
// seed track's name. Two runs with the same key produce the same clouds.
std::string segmentationKey(const PersonSegmenterOptions& options, const std::string& seedTrack);

struct CaptureSegmentationStatistics {
  std::int64_t frames = 0;
  std::int64_t failedFrames = 0;       // outcome other than Ok
  std::int64_t implausibleFrames = 0;  // of those, FrameSegmentation::Implausible
  std::int64_t unreadableFrames = 0;   // of those, depth frames that could not be read (skipped)
  bool captureFloor = false;  // one floor plane served every frame (else each searched its own)
  bool captureWall = false;
  double millisecondsPerFrame = 0.0;  // wall time (all threads) per frame, depth reading included
};

// Seeds for frame f are the seed track's tracked joints; a frame without any takes the last
// earlier frame that has some (a sensor loses a person for a moment, the person stays put).
// A frame that cannot be segmented gets no points and an outcome saying why.
// The floor and wall are found once for the capture (the planes most of 24 frames spread over
// it agree on), not per frame, and a frame whose person differs from its neighbours' beyond
// what a body does in a second is marked Implausible (docs/reestimation.md, section 1).
Result<PersonCloudSequence> segmentCapture(const Capture& capture, const SkeletonTrack& seedTrack,
                                           const PersonSegmenterOptions& options,
                                           const ProgressReporter& progress = {},
                                           CaptureSegmentationStatistics* statistics = nullptr);

// The plane most of `sampled` frames agree on (`planes`: those they found): each oriented with
// the camera on its positive side, the component-wise median, then only the planes within 10
// degrees and 5 cm of it; none when fewer than half the sampled frames found an agreeing plane.
std::optional<Eigen::Vector4f> consensusPlane(std::vector<Eigen::Vector4f> planes,
                                              std::size_t sampled);

// Seeds for a capture without a skeleton (a depth-only recording): the person is followed
// through the frames, each frame segmented quickly (every `followStride`-th pixel) from a single
// seed at the previous frame's person centroid, starting at `firstSeed`. The result is a track
// of one joint ("Centre", at the centroid; NotTracked where the person was not found) named
// after the first seed, to pass to segmentCapture as its seed track.
Result<SkeletonTrack> followPerson(const Capture& capture, const Eigen::Vector3f& firstSeed,
                                   const PersonSegmenterOptions& options,
                                   const ProgressReporter& progress = {}, int followStride = 3);

// Where to look for the person in a capture's first frame when nothing says: the median depth
// of the middle fifth of the image, at its centre.
Result<Eigen::Vector3f> centreSeed(const Capture& capture);
// The same in one depth frame; none when the middle of the image has no reading.
std::optional<Eigen::Vector3f> centreSeed(const DepthFrame& frame);

// What identifies the capture's data on disk: the name, size and modification time of every file
// under its source folder (the cache folder aside), or of its source file; empty when it has no
// source on disk. A cache made before any of its frames changed no longer matches.
std::string captureContentFingerprint(const Capture& capture);

// The key a cached sequence of `capture` holds: the parameters and the content fingerprint.
std::string personCloudCacheKey(const PersonSegmenterOptions& options,
                                const SkeletonTrack& seedTrack, const Capture& capture);

// The cache file of a capture's person clouds: <user cache folder>/person-clouds/<hash of the
// capture's path>-<hash of the key>.bin, never inside the capture (segue/util/CacheFolder.h).
// Empty (no caching) when there is no user cache folder or the capture has no folder.
std::filesystem::path personCloudCachePath(const std::filesystem::path& captureFolder,
                                           const std::string& key);

// Reads the cache when it exists and its key (the parameters and the capture's content
// fingerprint) matches, else segments and writes it. `fromCache` tells which happened. A cache that
// cannot be written is not an error (a read-only capture).
Result<PersonCloudSequence> loadOrSegmentCapture(
    const Capture& capture, const SkeletonTrack& seedTrack, const PersonSegmenterOptions& options,
    const std::filesystem::path& cacheFile, const ProgressReporter& progress,
    bool* fromCache = nullptr, CaptureSegmentationStatistics* statistics = nullptr);

}  // namespace segue
