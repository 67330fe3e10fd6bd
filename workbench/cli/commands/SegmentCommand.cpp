// segue segment <capture>: the person's points of one frame (floor and wall removed, the
// cluster nearest the sensor skeleton kept, voxel-downsampled), written as PLY or PCD; with
// --all, every frame into the person-cloud cache that reestimate reads.

#include <cstdio>
#include <iostream>
#include <limits>

#include "CaptureInputs.h"
#include "CliSupport.h"
#include "SegmentationFlags.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/cloud/PointCloudFile.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "segment";

struct SegmentCommandOptions {
  std::string input;
  std::int64_t frame = 0;
  std::string out;
  std::string seed;  // "x,y,z": a seed point instead of the sensor skeleton
  bool all = false;
  PersonSegmenterOptions segmentation;
  bool quiet = false;
};

int runSegment(const SegmentCommandOptions& options) {
  const ProgressReporter progress = stderrProgress(options.quiet);
  auto loaded = loadCaptureInputs({options.input}, progress);
  if (!loaded) return reportFailure(kCommand, loaded.status());
  if (loaded->size() != 1) {
    std::cerr << "segue segment: give one capture, not a session\n";
    return kExitUsageError;
  }
  const LoadedCapture& entry = loaded->front();
  const Capture& capture = *entry.capture;
  const SkeletonTrack* sensor = capture.track(TrackRole::Sensor);
  if (options.all) {
    if (sensor == nullptr) {
      return reportFailure(
          kCommand, Status(StatusCode::InvalidArgument, "capture has no sensor track to seed by"));
    }
    const std::string key = segmentationKey(options.segmentation, sensor->name());
    const auto cacheFile =
        entry.folder.empty() ? std::filesystem::path() : personCloudCachePath(entry.folder, key);
    CaptureSegmentationStatistics stats;
    auto sequence = segmentCapture(capture, *sensor, options.segmentation, progress, &stats);
    if (!sequence) return reportFailure(kCommand, sequence.status());
    sequence->setKey(personCloudCacheKey(options.segmentation, *sensor, capture));
    if (!cacheFile.empty()) {
      std::filesystem::create_directories(cacheFile.parent_path());
      if (Status written = writePersonCloudSequence(*sequence, cacheFile); !written) {
        return reportFailure(kCommand, written);
      }
    }
    std::printf(
        "segmented %lld frames: %.1f ms/frame (depth reading included, all threads), "
        "%lld frames without a person (%lld unreadable, skipped), %zu points in all%s%s\n",
        static_cast<long long>(stats.frames), stats.millisecondsPerFrame,
        static_cast<long long>(stats.failedFrames), static_cast<long long>(stats.unreadableFrames),
        sequence->pointCount(), cacheFile.empty() ? "" : "; cache ", cacheFile.string().c_str());
    return kExitOk;
  }
  std::vector<Eigen::Vector3f> seeds;
  if (!options.seed.empty()) {
    auto seed = parseSeedPoint(options.seed);
    if (!seed) return reportFailure(kCommand, seed.status());
    seeds.push_back(*seed);
  } else if (sensor != nullptr && options.frame >= 0 && options.frame < sensor->frameCount()) {
    const auto positions = sensor->positions(options.frame);
    const auto states = sensor->states(options.frame);
    for (std::size_t j = 0; j < positions.size(); ++j) {
      if (states[j] != TrackingState::NotTracked && positions[j].allFinite())
        seeds.push_back(positions[j]);
    }
  }
  if (seeds.empty()) {
    return reportFailure(kCommand,
                         Status(StatusCode::InvalidArgument,
                                "no tracked sensor joint in this frame: give --seed x,y,z",
                                Location{.frame = options.frame}));
  }
  auto depth = capture.depthFrame(options.frame);
  if (!depth) return reportFailure(kCommand, depth.status());
  auto person = PersonSegmenter(options.segmentation).run(**depth, seeds);
  if (!person) {
    Status status = person.status();
    return reportFailure(kCommand,
                         status.within(Location{.file = capture.name(), .frame = options.frame}));
  }
  const auto& s = person->statistics;
  std::printf(
      "frame %lld: %lld points in range, %lld after the voxel grid; floor %s (%lld points), "
      "wall %s (%lld points); %zu clusters (%d joined to the person's); person %zu points; "
      "%.1f ms\n",
      static_cast<long long>(options.frame), static_cast<long long>(s.inputPoints),
      static_cast<long long>(s.voxelPoints), s.floorFound ? "removed" : "not found",
      static_cast<long long>(s.floorPoints), s.wallFound ? "removed" : "not found",
      static_cast<long long>(s.wallPoints), person->clusters.size(), s.joinedClusters,
      person->points.size(), s.milliseconds);
  Eigen::Vector3f low = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f high = -low;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : person->points) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
    sum += p.cast<double>();
  }
  const Eigen::Vector3d centroid =
      sum / static_cast<double>(std::max<std::size_t>(person->points.size(), 1));
  std::printf("person extent %.2f x %.2f x %.2f m, centroid %.2f %.2f %.2f\n",
              static_cast<double>(high.x() - low.x()), static_cast<double>(high.y() - low.y()),
              static_cast<double>(high.z() - low.z()), centroid.x(), centroid.y(), centroid.z());
  if (!options.out.empty()) {
    if (Status written = writePointCloudFile(options.out, person->points); !written) {
      return reportFailure(kCommand, written);
    }
  }
  return kExitOk;
}

Command makeSegmentCommand(CLI::App& parent) {
  auto options = std::make_shared<SegmentCommandOptions>();
  CLI::App* app =
      parent.add_subcommand(kCommand, "Segment the person from a capture's depth frames");
  app->add_option("capture", options->input, "Capture")->required();
  app->add_option("--frame", options->frame, "Frame to segment")->capture_default_str();
  app->add_option("--out", options->out, "Write the person's points (.ply or .pcd)");
  app->add_option("--seed", options->seed,
                  "Seed point x,y,z (metres) instead of the sensor skeleton");
  app->add_flag("--all", options->all, "Segment every frame into the person-cloud cache");
  addSegmentationFlags(app, options->segmentation);
  app->add_flag("-q,--quiet", options->quiet, "No progress on stderr");
  return {app, [options] { return runSegment(*options); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeSegmentCommand);

}  // namespace segue::cli
