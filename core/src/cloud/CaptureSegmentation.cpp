#include "segue/cloud/CaptureSegmentation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <vector>

#include "segue/util/CacheFolder.h"

namespace segue {

std::vector<Eigen::Vector3f> segmentationSeeds(const SkeletonTrack& track, std::int64_t frame) {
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

std::string segmentationKey(const PersonSegmenterOptions& o, const std::string& seedTrack) {
  std::ostringstream key;
  key.precision(9);
  key << "segmenter=2;planes=capture;plausibility=1;seed-track=" << seedTrack
      << ";depth=" << o.minDepthMetres << ".." << o.maxDepthMetres << ";stride=" << o.pixelStride
      << ";leaf=" << o.voxelLeafMetres << ";floor=" << o.removeFloor << ";wall=" << o.removeWall
      << ";up=" << o.up.x() << "," << o.up.y() << "," << o.up.z()
      << ";floor-tilt=" << o.floorMaxTiltDegrees << ";wall-tilt=" << o.wallMaxTiltDegrees
      << ";plane-band=" << o.planeDistanceMetres << ";plane-iterations=" << o.planeIterations
      << ";plane-share=" << o.minPlaneFraction << ";plane-points=" << o.minPlanePoints
      << ";plane-clearance=" << o.planeSeedClearanceMetres
      << ";cluster=" << o.clusterToleranceMetres << ";cluster-points=" << o.minClusterPoints
      << ";seed-distance=" << o.maxSeedDistanceMetres << ";join=" << o.joinSeededClusters << ","
      << o.minSeedsToJoin << "," << o.joinSeedMetres << "," << o.joinBodyMetres;
  return key.str();
}

namespace {

// What one frame gave: its points and outcome, and the planes its own search found.
struct FrameResult {
  std::vector<Eigen::Vector3f> points;
  FrameSegmentation outcome = FrameSegmentation::NoSeed;
  Status depthError = Status::ok();  // NoDepth: why the frame could not be read
  std::optional<Eigen::Vector4f> floor, wall;
};

// Segments `frames` (indices into the capture) in parallel; results in the same order.
std::vector<FrameResult> segmentFrames(const Capture& capture, const SkeletonTrack& seedTrack,
                                       const std::vector<std::int64_t>& seedFrame,
                                       const PersonSegmenter& segmenter,
                                       std::span<const std::int64_t> frames) {
  std::vector<FrameResult> results(frames.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::int64_t f = frames[i];
    FrameResult& result = results[i];
    const std::int64_t seedFrom = seedFrame[static_cast<std::size_t>(f)];
    if (seedFrom < 0) continue;  // NoSeed
    auto depth = capture.depthFrame(f);
    if (!depth) {
      result.outcome = FrameSegmentation::NoDepth;
      result.depthError = Status(depth.status()).within(Location{.frame = f});
      continue;
    }
    auto person = segmenter.run(**depth, segmentationSeeds(seedTrack, seedFrom));
    if (!person) {
      result.outcome = FrameSegmentation::NoPerson;
      continue;
    }
    result.outcome = FrameSegmentation::Ok;
    result.points = std::move(person->points);
    const SegmentationStatistics& stats = person->statistics;
    if (stats.floorFound) result.floor = stats.floorPlane;
    if (stats.wallFound) result.wall = stats.wallPlane;
  }
  return results;
}

// The person's size in a frame, for telling a glitch from a body in motion.
struct CloudSize {
  double points = 0.0;
  double width = 0.0;   // the larger of the x and z extents, metres
  double height = 0.0;  // the y extent
};

CloudSize sizeOf(const std::vector<Eigen::Vector3f>& points) {
  if (points.empty()) return {};
  Eigen::Vector3f low = points.front(), high = points.front();
  for (const auto& p : points) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const Eigen::Vector3f extent = high - low;
  return {static_cast<double>(points.size()), std::max(extent.x(), extent.z()), extent.y()};
}

double medianOf(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                   values.end());
  return values[values.size() / 2];
}

// Marks Ok frames whose person differs from the segmented frames within a second either side
// beyond what a body does in that time: more than twice or under 0.4 times their median point
// count, or 0.8 m wider or 0.5 m taller than their median. A frame with fewer than five such
// neighbours is not judged.
void markImplausibleFrames(std::vector<FrameResult>& results, double fps) {
  const auto radius = static_cast<std::int64_t>(std::max(1.0, std::round(fps)));
  std::vector<CloudSize> sizes(results.size());
  for (std::size_t f = 0; f < results.size(); ++f)
    sizes[f] = sizeOf(results[f].points);
  std::vector<std::uint8_t> implausible(results.size(), 0);
  const auto frames = static_cast<std::int64_t>(results.size());
  for (std::int64_t f = 0; f < frames; ++f) {
    if (results[static_cast<std::size_t>(f)].outcome != FrameSegmentation::Ok) continue;
    std::vector<double> counts, widths, heights;
    for (std::int64_t g = std::max<std::int64_t>(0, f - radius);
         g <= std::min(frames - 1, f + radius); ++g) {
      if (g == f || results[static_cast<std::size_t>(g)].outcome != FrameSegmentation::Ok) continue;
      const CloudSize& s = sizes[static_cast<std::size_t>(g)];
      counts.push_back(s.points);
      widths.push_back(s.width);
      heights.push_back(s.height);
    }
    if (counts.size() < 5) continue;
    const CloudSize& s = sizes[static_cast<std::size_t>(f)];
    const double count = medianOf(counts);
    implausible[static_cast<std::size_t>(f)] = s.points > 2.0 * count || s.points < 0.4 * count ||
                                               s.width > medianOf(widths) + 0.8 ||
                                               s.height > medianOf(heights) + 0.5;
  }
  for (std::size_t f = 0; f < results.size(); ++f) {
    if (implausible[f] == 0) continue;
    results[f].outcome = FrameSegmentation::Implausible;
    results[f].points.clear();
  }
}

}  // namespace

std::optional<Eigen::Vector4f> consensusPlane(std::vector<Eigen::Vector4f> planes,
                                              std::size_t sampled) {
  if (planes.size() < 3 || 2 * planes.size() < sampled) return std::nullopt;
  for (Eigen::Vector4f& plane : planes) {
    if (plane[3] < 0.0F) plane = -plane;
  }
  const auto median = [](const std::vector<Eigen::Vector4f>& of) {
    Eigen::Vector4f m;
    for (int c = 0; c < 4; ++c) {
      std::vector<float> values;
      for (const auto& plane : of)
        values.push_back(plane[c]);
      std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                       values.end());
      m[c] = values[values.size() / 2];
    }
    const float norm = m.head<3>().norm();
    return norm > 0.0F ? Eigen::Vector4f(m / norm) : m;
  };
  const Eigen::Vector4f first = median(planes);
  std::vector<Eigen::Vector4f> agreeing;
  const float cosLimit = std::cos(10.0F * static_cast<float>(std::numbers::pi) / 180.0F);
  for (const auto& plane : planes) {
    if (plane.head<3>().dot(first.head<3>()) >= cosLimit && std::abs(plane[3] - first[3]) <= 0.05F)
      agreeing.push_back(plane);
  }
  if (agreeing.size() < 3 || 2 * agreeing.size() < sampled) return std::nullopt;
  return median(agreeing);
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
  std::vector<std::int64_t> seeded;
  std::int64_t last = -1;
  for (std::int64_t f = 0; f < frames; ++f) {
    if (!segmentationSeeds(seedTrack, f).empty()) last = f;
    seedFrame[static_cast<std::size_t>(f)] = last;
    if (last >= 0) seeded.push_back(f);
  }
  const auto started = std::chrono::steady_clock::now();

  // Pass 1: the floor and wall of the room, from frames spread over the capture. A camera that
  // stands still sees the same planes in every frame; one frame's search can miss or tilt them
  // (the person hides part of the floor), leaving floor in the person's cluster.
  PersonSegmenterOptions withPlanes = options;
  CaptureSegmentationStatistics stats;
  constexpr std::size_t kPlaneSamples = 24;
  std::vector<std::int64_t> samples;
  for (std::size_t k = 0; k < kPlaneSamples && !seeded.empty(); ++k) {
    const std::size_t at = (2 * k + 1) * seeded.size() / (2 * kPlaneSamples);
    if (samples.empty() || samples.back() != seeded[at]) samples.push_back(seeded[at]);
  }
  if ((options.removeFloor && !options.knownFloor) || (options.removeWall && !options.knownWall)) {
    progress.report(0.0, "finding the floor and wall of " + capture.name());
    const std::vector<FrameResult> sampled =
        segmentFrames(capture, seedTrack, seedFrame, PersonSegmenter(options), samples);
    std::vector<Eigen::Vector4f> floors, walls;
    for (const FrameResult& r : sampled) {
      if (r.floor) floors.push_back(*r.floor);
      if (r.wall) walls.push_back(*r.wall);
    }
    if (options.removeFloor && !options.knownFloor) {
      withPlanes.knownFloor = consensusPlane(floors, samples.size());
    }
    if (options.removeWall && !options.knownWall) {
      withPlanes.knownWall = consensusPlane(walls, samples.size());
    }
  }
  stats.captureFloor = withPlanes.knownFloor.has_value();
  stats.captureWall = withPlanes.knownWall.has_value();

  // Pass 2: every frame with those planes, in batches so that progress and cancelling work.
  const PersonSegmenter segmenter(withPlanes);
  std::vector<FrameResult> results;
  results.reserve(static_cast<std::size_t>(frames));
  constexpr std::int64_t kBatch = 128;
  for (std::int64_t begin = 0; begin < frames; begin += kBatch) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "segmentation cancelled");
    const std::int64_t count = std::min(kBatch, frames - begin);
    std::vector<std::int64_t> batch(static_cast<std::size_t>(count));
    for (std::int64_t i = 0; i < count; ++i)
      batch[static_cast<std::size_t>(i)] = begin + i;
    for (FrameResult& r : segmentFrames(capture, seedTrack, seedFrame, segmenter, batch))
      results.push_back(std::move(r));
    progress.report(static_cast<double>(begin + count) / static_cast<double>(frames),
                    "segmented " + std::to_string(begin + count) + " of " + std::to_string(frames) +
                        " frames of " + capture.name());
  }
  // A frame that cannot be read is an error, not a frame without a person.
  for (const FrameResult& r : results) {
    if (r.outcome != FrameSegmentation::NoDepth) continue;
    ++stats.unreadableFrames;
    if (!options.skipUnreadableFrames) {
      return Status(r.depthError.code(),
                    "a depth frame cannot be read (--skip-unreadable leaves such frames without "
                    "a person): " +
                        r.depthError.message(),
                    r.depthError.where());
    }
  }
  markImplausibleFrames(results, capture.fps());

  PersonCloudSequence sequence;
  sequence.setKey(segmentationKey(options, seedTrack.name()));
  for (const FrameResult& r : results) {
    sequence.append(r.points, r.outcome);
    if (r.outcome != FrameSegmentation::Ok) ++stats.failedFrames;
    if (r.outcome == FrameSegmentation::Implausible) ++stats.implausibleFrames;
  }
  if (statistics != nullptr) {
    stats.frames = frames;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
    stats.millisecondsPerFrame = frames == 0 ? 0.0 : ms / static_cast<double>(frames);
    *statistics = stats;
  }
  return sequence;
}

std::string captureContentFingerprint(const Capture& capture) {
  const std::filesystem::path& source = capture.sourcePath();
  if (source.empty()) return {};
  std::error_code error;
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  std::int64_t files = 0;
  const auto mix = [&hash](const std::string& text) {
    for (unsigned char c : text) {
      hash ^= c;
      hash *= 0x100000001b3ULL;
    }
  };
  const auto add = [&](const std::filesystem::path& file, const std::string& name) {
    const auto size = std::filesystem::file_size(file, error);
    const auto time = std::filesystem::last_write_time(file, error);
    if (error) return;
    mix(name + '\0' + std::to_string(size) + '\0' +
        std::to_string(time.time_since_epoch().count()) + '\n');
    ++files;
  };
  if (std::filesystem::is_directory(source, error)) {
    // Sorted, so that the order a file system lists entries in does not matter.
    std::vector<std::filesystem::path> entries;
    for (auto it = std::filesystem::recursive_directory_iterator(source, error);
         !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
      const std::string name = it->path().filename().string();
      if (it->is_directory(error) && (name == "cache" || name.starts_with("."))) {
        it.disable_recursion_pending();
        continue;
      }
      if (!name.starts_with(".") && it->is_regular_file(error)) entries.push_back(it->path());
    }
    std::sort(entries.begin(), entries.end());
    for (const auto& file : entries)
      add(file, file.lexically_relative(source).string());
  } else {
    add(source, source.filename().string());
  }
  char text[48];
  std::snprintf(text, sizeof(text), "%lld-%016llx", static_cast<long long>(files),
                static_cast<unsigned long long>(hash));
  return text;
}

std::string personCloudCacheKey(const PersonSegmenterOptions& options,
                                const SkeletonTrack& seedTrack, const Capture& capture) {
  return segmentationKey(options, seedTrack.name()) +
         ";content=" + captureContentFingerprint(capture);
}

std::filesystem::path personCloudCachePath(const std::filesystem::path& captureFolder,
                                           const std::string& key) {
  return captureCacheFile("person-clouds", captureFolder, key);
}

Result<PersonCloudSequence> loadOrSegmentCapture(const Capture& capture,
                                                 const SkeletonTrack& seedTrack,
                                                 const PersonSegmenterOptions& options,
                                                 const std::filesystem::path& cacheFile,
                                                 const ProgressReporter& progress, bool* fromCache,
                                                 CaptureSegmentationStatistics* statistics) {
  // The cache file is named by the parameters; inside it, the key also holds the content, so
  // that replaced frames are segmented again (into the same file).
  const std::string key = personCloudCacheKey(options, seedTrack, capture);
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
  sequence->setKey(key);
  if (!cacheFile.empty()) {
    std::filesystem::create_directories(cacheFile.parent_path(), error);
    if (!error && writePersonCloudSequence(*sequence, cacheFile)) {
      pruneCacheFolder(cacheFile.parent_path(), kDefaultCacheBytes);
    }
  }
  return sequence;
}

std::optional<Eigen::Vector3f> centreSeed(const DepthFrame& frame) {
  const Intrinsics& k = frame.intrinsics();
  std::vector<std::uint16_t> readings;
  for (int v = 2 * k.height / 5; v < 3 * k.height / 5; ++v) {
    for (int u = 2 * k.width / 5; u < 3 * k.width / 5; ++u) {
      const std::uint16_t mm = frame.at(u, v);
      if (mm != 0) readings.push_back(mm);
    }
  }
  if (readings.empty()) return std::nullopt;
  std::nth_element(readings.begin(),
                   readings.begin() + static_cast<std::ptrdiff_t>(readings.size() / 2),
                   readings.end());
  return k.unproject(k.cx, k.cy, readings[readings.size() / 2] / 1000.0);
}

Result<Eigen::Vector3f> centreSeed(const Capture& capture) {
  if (!capture.hasDepth() || capture.frameCount() == 0) {
    return Status(StatusCode::InvalidArgument,
                  "capture '" + capture.name() + "' has no depth frames to find a person in");
  }
  auto depth = capture.depthFrame(0);
  if (!depth) return depth.status();
  const std::optional<Eigen::Vector3f> seed = centreSeed(**depth);
  if (!seed) {
    return Status(StatusCode::InvalidArgument,
                  "the first depth frame of '" + capture.name() +
                      "' has no reading in the middle of the image: give a seed point");
  }
  return *seed;
}

Result<SkeletonTrack> followPerson(const Capture& capture, const Eigen::Vector3f& firstSeed,
                                   const PersonSegmenterOptions& options,
                                   const ProgressReporter& progress, int followStride) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (!capture.hasDepth()) {
    return Status(StatusCode::InvalidArgument,
                  "capture '" + capture.name() + "' has no depth frames to follow a person in");
  }
  static const JointSet centreSet =
      JointSet::create("centre", {{"Centre", -1, Anatomy::Pelvis}}).value();
  std::ostringstream name;
  name.precision(3);
  name << std::fixed << "follow@" << firstSeed.x() << "," << firstSeed.y() << "," << firstSeed.z();
  SkeletonTrack track(name.str(), TrackRole::Derived, sharedJointSet(centreSet));
  PersonSegmenterOptions quick = options;
  quick.pixelStride = std::max(options.pixelStride, followStride);
  quick.voxelLeafMetres = std::max(options.voxelLeafMetres, 0.04);
  quick.minClusterPoints = std::max(10, options.minClusterPoints / (followStride * followStride));
  const PersonSegmenter segmenter(quick);
  Eigen::Vector3f seed = firstSeed;
  const std::int64_t frames = capture.frameCount();
  track.reserve(frames);
  for (std::int64_t f = 0; f < frames; ++f) {
    if (progress.cancelled())
      return Status(StatusCode::Cancelled, "following the person cancelled");
    if (f % 30 == 0) {
      progress.report(static_cast<double>(f) / static_cast<double>(frames),
                      "following the person through " + capture.name());
    }
    auto depth = capture.depthFrame(f);
    if (!depth && !options.skipUnreadableFrames) return depth.status();
    bool found = false;
    if (depth) {
      auto person = segmenter.run(**depth, std::span(&seed, 1));
      if (person && !person->points.empty()) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3f& p : person->points)
          sum += p.cast<double>();
        seed = (sum / static_cast<double>(person->points.size())).cast<float>();
        found = true;
      }
    }
    const TrackingState state = found ? TrackingState::Tracked : TrackingState::NotTracked;
    const float confidence = found ? 1.0F : 0.0F;
    track.appendFrame(static_cast<double>(f) / capture.fps(), std::span(&seed, 1),
                      std::span(&state, 1), std::span(&confidence, 1));
  }
  progress.report(1.0, "followed the person through " + capture.name());
  return track;
}

}  // namespace segue
