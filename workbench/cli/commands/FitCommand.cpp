// segue fit <capture|session>...: a skeleton fitted to the person's points in every frame
// (docs/fitting.md). Works on depth-only captures (the person is followed from a seed point);
// with a sensor skeleton, its bones size the body unless --bones height is given.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "CaptureInputs.h"
#include "CliSupport.h"
#include "PersonClouds.h"
#include "SegmentationFlags.h"
#include "segue/analysis/PersonCloudViews.h"
#include "segue/capture/NativeFormat.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/fitting/CaptureFitting.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/util/AtomicFile.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "fit";

struct FitCommandOptions {
  std::vector<std::string> inputs;
  PersonSegmenterOptions segmentation;
  SkeletonFittingOptions fitting;
  std::string bones = "sensor";
  std::string seed;
  bool noCache = false;
  std::string out;
  bool force = false;
  std::string report;
  bool quiet = false;
};

// The person's points of every frame: seeded by the sensor skeleton where there is one, else by
// following the person from a seed point.
Result<PersonCloudSequence> personClouds(const LoadedCapture& entry,
                                         const FitCommandOptions& options,
                                         const ProgressReporter& progress) {
  const Capture& capture = *entry.capture;
  std::optional<Eigen::Vector3f> seed;
  if (!options.seed.empty()) {
    Result<Eigen::Vector3f> parsed = parseSeedPoint(options.seed);
    if (!parsed) return parsed.status();
    seed = *parsed;
  }
  auto seeds = segmentationSeedsFor(capture, seed, options.segmentation, progress);
  if (!seeds) return seeds.status();
  if (seeds->followed && !options.quiet) {
    std::fprintf(stderr, "%s: followed the person from %.2f, %.2f, %.2f m\n",
                 capture.name().c_str(), static_cast<double>(seeds->firstSeed.x()),
                 static_cast<double>(seeds->firstSeed.y()),
                 static_cast<double>(seeds->firstSeed.z()));
  }
  return loadPersonCloudSequence(entry, seeds->track(), options.segmentation, !options.noCache,
                                 options.quiet, progress);
}

double meanJointError(const SkeletonTrack& track, const SkeletonTrack& truth) {
  double sum = 0.0;
  std::int64_t samples = 0;
  const JointMapping mapping = JointMapping::between(track.jointSet(), truth.jointSet());
  for (std::int64_t f = 0; f < std::min(track.frameCount(), truth.frameCount()); ++f) {
    for (int j = 0; j < track.jointCount(); ++j) {
      const int t = mapping.fromToTarget[static_cast<std::size_t>(j)];
      if (t < 0 || track.states(f)[static_cast<std::size_t>(j)] == TrackingState::NotTracked)
        continue;
      sum += static_cast<double>((track.position(f, j) - truth.position(f, t)).norm());
      ++samples;
    }
  }
  return samples > 0 ? sum / static_cast<double>(samples) : std::nan("");
}

nlohmann::json reportEntry(const std::string& name, const SkeletonFit& fit,
                           const Capture& capture) {
  const SkeletonFitSummary& s = fit.summary;
  nlohmann::json entry = {{"name", name},
                          {"frames", s.frames},
                          {"tracked", s.tracked},
                          {"reinitialised", s.reinitialised},
                          {"not_tracked", s.notTracked},
                          {"mean_surface_distance_m", s.meanSurfaceMetres},
                          {"height_m", s.heightMetres},
                          {"girth", s.girth},
                          {"bones_from_sensor", s.bonesFromSensor},
                          {"fit_seconds", s.fitSeconds}};
  if (const SkeletonTrack* truth = capture.track(TrackRole::GroundTruth)) {
    entry["mean_joint_error_m"] = meanJointError(fit.track, *truth);
    if (const SkeletonTrack* sensor = capture.track(TrackRole::Sensor))
      entry["sensor_mean_joint_error_m"] = meanJointError(*sensor, *truth);
  }
  nlohmann::json status = nlohmann::json::array(), reason = nlohmann::json::array(),
                 surface = nlohmann::json::array(), outside = nlohmann::json::array(),
                 unexplained = nlohmann::json::array(), points = nlohmann::json::array();
  for (const FittedFrame& frame : fit.frames) {
    status.push_back(toString(frame.status));
    reason.push_back(toString(frame.reason));
    surface.push_back(frame.meanSurfaceMetres);
    outside.push_back(frame.outsideFraction);
    unexplained.push_back(frame.unexplainedFraction);
    points.push_back(frame.points);
  }
  entry["frames_detail"] = {{"status", status},
                            {"reason", reason},
                            {"points", points},
                            {"surface_distance_m", surface},
                            {"outside_silhouette", outside},
                            {"unexplained_points", unexplained}};
  return entry;
}

int runFit(const FitCommandOptions& options) {
  const ProgressReporter progress = stderrProgress(options.quiet);
  if (options.bones != "sensor" && options.bones != "height") {
    std::cerr << "segue fit: --bones must be sensor or height\n";
    return kExitUsageError;
  }
  if (Status valid = options.segmentation.validate(); !valid) return reportFailure(kCommand, valid);
  SkeletonFittingOptions fitting = options.fitting;
  fitting.bonesFromSensor = options.bones == "sensor";
  fitting.voxelLeafMetres = options.segmentation.voxelLeafMetres;
  if (Status valid = fitting.validate(); !valid) return reportFailure(kCommand, valid);
  auto loaded = loadCaptureInputs(options.inputs, progress);
  if (!loaded) return reportFailure(kCommand, loaded.status());
  if (!options.out.empty() && loaded->size() != 1) {
    std::cerr << "segue fit: --out writes one capture; give a single capture\n";
    return kExitUsageError;
  }
  nlohmann::json report = {{"captures", nlohmann::json::array()}};
  for (LoadedCapture& entry : *loaded) {
    Capture& capture = *entry.capture;
    if (!capture.hasDepth())
      return reportFailure(kCommand, fitPersonClouds(capture, {}, fitting).status());
    auto clouds = personClouds(entry, options, progress);
    if (!clouds) return reportFailure(kCommand, clouds.status());
    const std::vector<PointSetView> views = pointSetViews(*clouds);
    auto fit = fitPersonClouds(capture, views, fitting, progress);
    if (!fit) return reportFailure(kCommand, fit.status());
    const SkeletonTrack* sensor = capture.track(TrackRole::Sensor);
    const SkeletonFitSummary& s = fit->summary;
    std::printf(
        "%s: %lld frames, %lld tracked, %lld re-initialised, %lld not tracked; mean point "
        "to body %.4f m; body %.2f m tall, girth %.2f (bones from %s); %.0f frames/s\n",
        entry.name.c_str(), static_cast<long long>(s.frames), static_cast<long long>(s.tracked),
        static_cast<long long>(s.reinitialised), static_cast<long long>(s.notTracked),
        s.meanSurfaceMetres, s.heightMetres, s.girth,
        s.bonesFromSensor ? "the sensor skeleton" : "the person's height", s.framesPerSecond());
    std::map<std::string, std::int64_t> reasons;
    for (const FittedFrame& frame : fit->frames)
      if (frame.status == FittedFrameStatus::NotTracked) ++reasons[toString(frame.reason)];
    for (const auto& [reason, count] : reasons)
      std::printf("  %lld frames not tracked: %s\n", static_cast<long long>(count), reason.c_str());
    if (const SkeletonTrack* truth = capture.track(TrackRole::GroundTruth)) {
      std::printf("  mean joint error vs ground truth: fitted %.4f m",
                  meanJointError(fit->track, *truth));
      if (sensor != nullptr) std::printf(", sensor %.4f m", meanJointError(*sensor, *truth));
      std::printf("\n");
    }
    report["captures"].push_back(reportEntry(entry.name, *fit, capture));
    if (!options.out.empty()) {
      auto& tracks = capture.tracks();
      std::erase_if(tracks, [](const SkeletonTrack& t) { return t.role() == TrackRole::Fitted; });
      tracks.push_back(std::move(fit->track));
      NativeWriteOptions write;
      write.overwrite = options.force;
      if (Status written = writeNativeCapture(capture, options.out, write, progress); !written)
        return reportFailure(kCommand, written);
      std::printf("wrote %s with the fitted track\n", options.out.c_str());
    }
  }
  if (!options.report.empty()) {
    AtomicFileWriter writer(options.report);
    Status written = writer.append(report.dump(1) + "\n");
    if (written) written = writer.commit();
    if (!written) return reportFailure(kCommand, written);
  }
  return kExitOk;
}

Command makeFitCommand(CLI::App& parent) {
  auto options = std::make_shared<FitCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      kCommand,
      "Fit an articulated body to the person's points in every frame: a skeleton for depth-only "
      "captures, or one to set beside the sensor's");
  app->add_option("inputs", options->inputs, "Captures or sessions")->required();
  app->add_option("--bones", options->bones,
                  "Size the body from the sensor skeleton (when there is one) or from the height "
                  "the person's points span")
      ->capture_default_str();
  app->add_option("--seed", options->seed,
                  "x,y,z (metres, camera frame): where the person stands in the first frame, to "
                  "follow them from (default: the sensor skeleton, else the middle of the image)");
  app->add_option("--lost-distance", options->fitting.lostSurfaceMetres,
                  "Mean point-to-body distance, metres, above which tracking is lost and restarted")
      ->capture_default_str();
  app->add_option(
         "--lost-unexplained", options->fitting.lostUnexplainedFraction,
         "Share of the points farther than 5 cm from the body above which tracking is lost")
      ->capture_default_str();
  app->add_option("--min-points", options->fitting.minimumPoints,
                  "Frames with fewer person points are not tracked")
      ->capture_default_str();
  app->add_flag("--no-cache", options->noCache, "Segment again and do not write the cache");
  addSegmentationFlags(app, options->segmentation);
  app->add_option("--out", options->out,
                  "Write the capture, with the fitted track, to this folder");
  app->add_flag("--force", options->force, "Replace an existing --out folder");
  app->add_option("--report", options->report,
                  "Write a JSON report (summaries and per-frame status)");
  app->add_flag("-q,--quiet", options->quiet, "No progress on stderr");
  return {app, [options] { return runFit(*options); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeFitCommand);

}  // namespace segue::cli
