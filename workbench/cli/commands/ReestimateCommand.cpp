// segue reestimate <capture|session>...: exemplar re-estimation of the sensor skeleton
// (the motion-graph paper §3.1). Person clouds come from the segmentation cache beside each capture
// (computed and cached on first use), so another threshold does not segment again.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "CaptureInputs.h"
#include "CliSupport.h"
#include "PersonClouds.h"
#include "SegmentationFlags.h"
#include "segue/analysis/ExemplarReestimator.h"
#include "segue/capture/NativeFormat.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/fitting/ReestimationRefinement.h"
#include "segue/session/ParameterKeys.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "reestimate";

struct ReestimateCommandOptions {
  std::vector<std::string> inputs;
  ExemplarReestimatorOptions reestimation;
  PersonSegmenterOptions segmentation;
  std::string pool = "capture";
  std::string measure = "joint";
  bool bruteForce = false;
  bool refine = false;
  std::string refineAccept = "body";
  bool noCache = false;
  std::string out;
  std::string report;
  bool force = false;
  bool quiet = false;
};

nlohmann::json number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json jointErrors(const JointErrors& errors, const std::vector<std::string>& names) {
  nlohmann::json perJoint = nlohmann::json::object();
  for (std::size_t j = 0; j < names.size(); ++j)
    perJoint[names[j]] = number(errors.meanMetres[j]);
  return {{"overall_m", number(errors.overallMetres)}, {"per_joint_m", perJoint}};
}

nlohmann::json reportJson(const ReestimationResult& result, const ReestimateCommandOptions& options,
                          double segmentationSeconds) {
  const auto& o = result.options;
  nlohmann::json report;
  report["parameters"] = {{"threshold_m", o.thresholdMetres},
                          {"measure", toString(o.measure)},
                          {"pool", toString(o.pool)},
                          {"align_translation", o.alignTranslation},
                          {"search", toString(o.search)},
                          {"segmentation_key", segmentationKey(options.segmentation, "sensor")}};
  report["search"] = {{"queries", result.search.queries},
                      {"pool_pairs", result.search.poolPairs},
                      {"coarse_bounds", result.search.coarseBounds},
                      {"fine_bounds", result.search.fineBounds},
                      {"exact_scores", result.search.exactScores},
                      {"search_seconds", result.search.searchSeconds},
                      {"segmentation_seconds", segmentationSeconds}};
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t c = 0; c < result.captures.size(); ++c) {
    const CaptureReestimation& capture = result.captures[c];
    const auto& s = capture.summary;
    nlohmann::json entry = {{"name", capture.captureName},
                            {"frames", s.frames},
                            {"valid", s.valid},
                            {"exemplar", s.exemplar},
                            {"reestimated", s.reestimated},
                            {"rejected", s.rejected},
                            {"refined", s.refined},
                            {"no_points", s.noPoints},
                            {"implausible_segmentation", s.implausibleSegmentation},
                            {"no_sensor_skeleton", s.noSensorSkeleton},
                            {"fraction_valid_before", number(s.fractionValidBefore())},
                            {"fraction_valid_after", number(s.fractionValidAfter())},
                            {"fraction_rejected", number(s.fractionRejected())}};
    if (capture.truth) {
      const TruthComparison& t = *capture.truth;
      entry["truth"] = {{"accepted_frames",
                         {{"sensor", jointErrors(t.sensorAccepted, t.jointNames)},
                          {"reestimated", jointErrors(t.reestimatedAccepted, t.jointNames)}}},
                        {"reestimated_frames",
                         {{"sensor", jointErrors(t.sensorChanged, t.jointNames)},
                          {"reestimated", jointErrors(t.reestimatedChanged, t.jointNames)}}}};
    }
    nlohmann::json status = nlohmann::json::array(), before = nlohmann::json::array(),
                   after = nlohmann::json::array(), exemplar = nlohmann::json::array();
    for (const FrameReestimation& frame : capture.frames) {
      status.push_back(toString(frame.status));
      before.push_back(number(frame.fitBefore));
      after.push_back(number(frame.fitAfter));
      exemplar.push_back(
          frame.exemplarFrame < 0
              ? nlohmann::json(nullptr)
              : nlohmann::json::array(
                    {result.captures[static_cast<std::size_t>(frame.exemplarCapture)].captureName,
                     frame.exemplarFrame}));
    }
    entry["frames_detail"] = {{"status", status},
                              {"fit_before_m", before},
                              {"fit_after_m", after},
                              {"exemplar", exemplar}};
    list.push_back(std::move(entry));
  }
  report["captures"] = std::move(list);
  return report;
}

void printSummary(const ReestimationResult& result) {
  for (const CaptureReestimation& capture : result.captures) {
    const auto& s = capture.summary;
    std::printf(
        "%s: %lld frames, valid before %.1f%%, after %.1f%%, rejected %.1f%% "
        "(%lld re-estimated from %lld exemplar candidates%s)\n",
        capture.captureName.c_str(), static_cast<long long>(s.frames),
        100.0 * s.fractionValidBefore(), 100.0 * s.fractionValidAfter(),
        100.0 * s.fractionRejected(), static_cast<long long>(s.reestimated),
        static_cast<long long>(s.exemplarCandidates),
        s.refined > 0 ? (", " + std::to_string(s.refined) + " refined by a body fit").c_str() : "");
    if (s.noPoints > 0) {
      std::printf("  %lld frames have no person points (segmentation found no one)\n",
                  static_cast<long long>(s.noPoints));
    }
    if (s.noSensorSkeleton > 0) {
      std::printf("  %lld frames have no tracked sensor joint\n",
                  static_cast<long long>(s.noSensorSkeleton));
    }
    if (s.exemplarCandidates == 0) {
      std::printf(
          "  no frame passes the threshold with its own skeleton: there are no exemplars\n");
    }
    if (capture.truth) {
      const TruthComparison& t = *capture.truth;
      std::printf(
          "  mean joint error vs ground truth on accepted frames: sensor %.4f m, "
          "re-estimated %.4f m; on re-estimated frames: %.4f m -> %.4f m\n",
          t.sensorAccepted.overallMetres, t.reestimatedAccepted.overallMetres,
          t.sensorChanged.overallMetres, t.reestimatedChanged.overallMetres);
    }
  }
  std::printf("search (%s): %lld failing frames, %lld exact scores of %lld pairs, %.3f s\n",
              toString(result.options.search), static_cast<long long>(result.search.queries),
              static_cast<long long>(result.search.exactScores),
              static_cast<long long>(result.search.poolPairs), result.search.searchSeconds);
}

int runReestimate(ReestimateCommandOptions options, const CLI::App& app) {
  const ProgressReporter progress = stderrProgress(options.quiet);
  if (options.pool != "capture" && options.pool != "session") {
    std::cerr << "segue reestimate: --pool must be capture or session\n";
    return kExitUsageError;
  }
  if (options.refineAccept != "body" && options.refineAccept != "paper") {
    std::cerr << "segue reestimate: --refine-accept must be body or paper\n";
    return kExitUsageError;
  }
  if (options.measure != "joint" && options.measure != "bone") {
    std::cerr << "segue reestimate: --measure must be joint or bone\n";
    return kExitUsageError;
  }
  options.reestimation.pool =
      options.pool == "session" ? ExemplarPool::Session : ExemplarPool::Capture;
  options.reestimation.measure =
      options.measure == "bone" ? FitMeasure::NearestBone : FitMeasure::NearestJoint;
  options.reestimation.search =
      options.bruteForce ? ExemplarSearch::BruteForce : ExemplarSearch::Pruned;
  if (Status valid = options.reestimation.validate(); !valid) return reportFailure(kCommand, valid);
  if (Status valid = options.segmentation.validate(); !valid) return reportFailure(kCommand, valid);

  std::optional<ParameterSet> sessionParameters;
  auto loaded = loadCaptureInputs(options.inputs, progress, &sessionParameters);
  if (!loaded) return reportFailure(kCommand, loaded.status());
  if (sessionParameters && app.count("--refine") == 0)
    options.refine = sessionParameters->getBool(parameter_keys::kFitRefine, false);
  if (sessionParameters && app.count("--threshold") == 0) {
    options.reestimation.thresholdMetres = sessionParameters->getDouble(
        parameter_keys::kFitThreshold, options.reestimation.thresholdMetres);
    if (Status valid = options.reestimation.validate(); !valid) {
      return reportFailure(kCommand, valid);
    }
  }
  if (!options.out.empty() && loaded->size() != 1) {
    std::cerr << "segue reestimate: --out writes one capture; give a single capture\n";
    return kExitUsageError;
  }
  auto clouds =
      loadPersonClouds(*loaded, options.segmentation, !options.noCache, options.quiet, progress);
  if (!clouds) return reportFailure(kCommand, clouds.status());
  const double segmentationSeconds = clouds->seconds;
  const std::vector<ReestimationInput> inputs = reestimationInputs(*loaded, *clouds);
  auto result = ExemplarReestimator(options.reestimation).run(inputs, progress);
  if (!result) return reportFailure(kCommand, result.status());
  std::optional<RefinementStatistics> refinement;
  if (options.refine) {
    std::vector<std::optional<Intrinsics>> intrinsics;
    for (const LoadedCapture& entry : *loaded) {
      const DepthSource* depth = entry.capture->depthSource();
      intrinsics.push_back(depth != nullptr ? std::optional<Intrinsics>(depth->intrinsics())
                                            : std::nullopt);
    }
    RefinementOptions refinementOptions;
    refinementOptions.acceptance = options.refineAccept == "paper"
                                       ? RefinementAcceptance::PaperMeasure
                                       : RefinementAcceptance::BodyFit;
    auto refined = refineReestimation(inputs, intrinsics, refinementOptions, *result, progress);
    if (!refined) return reportFailure(kCommand, refined.status());
    refinement = *refined;
  }
  printSummary(*result);
  if (refinement) {
    std::printf(
        "refinement: %lld of %lld failing or re-estimated frames refined (%lld of them "
        "rejected by the exemplars), %.2f s\n",
        static_cast<long long>(refinement->refined), static_cast<long long>(refinement->attempted),
        static_cast<long long>(refinement->rescued), refinement->seconds);
  }

  if (!options.report.empty()) {
    std::ofstream out(options.report);
    nlohmann::json report = reportJson(*result, options, segmentationSeconds);
    if (refinement) {
      report["refinement"] = {{"acceptance", options.refineAccept},
                              {"attempted", refinement->attempted},
                              {"refined", refinement->refined},
                              {"rescued", refinement->rescued},
                              {"seconds", refinement->seconds}};
    }
    out << report.dump(1) << "\n";
    if (!out) {
      return reportFailure(kCommand, Status(StatusCode::IoError, "cannot write the report",
                                            Location{.file = options.report}));
    }
  }
  if (!options.out.empty()) {
    Capture& capture = *(*loaded)[0].capture;
    auto& tracks = capture.tracks();
    std::erase_if(tracks,
                  [](const SkeletonTrack& t) { return t.role() == TrackRole::Reestimated; });
    tracks.push_back(std::move(result->captures[0].track));
    NativeWriteOptions write;
    write.overwrite = options.force;
    if (Status written = writeNativeCapture(capture, options.out, write, progress); !written) {
      return reportFailure(kCommand, written);
    }
    std::printf("wrote %s with the re-estimated track\n", options.out.c_str());
  }
  return kExitOk;
}

Command makeReestimateCommand(CLI::App& parent) {
  auto options = std::make_shared<ReestimateCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      kCommand,
      "Re-estimate the sensor skeleton from exemplar frames (the motion-graph paper section 3.1)");
  app->add_option("inputs", options->inputs, "Captures or sessions")->required();
  app->add_option("--threshold", options->reestimation.thresholdMetres,
                  "Fit threshold, metres: a frame passes at or below it; default: the session's "
                  "fit.threshold, else 0.1");
  app->add_option("--pool", options->pool, "Exemplars from the same capture or the whole session")
      ->capture_default_str();
  app->add_option("--measure", options->measure, "Fit to the nearest joint (paper) or bone")
      ->capture_default_str();
  app->add_flag("--align", options->reestimation.alignTranslation,
                "Move the exemplar onto the frame's point centroid before scoring");
  app->add_flag("--brute-force", options->bruteForce, "Score every exemplar (reference search)");
  app->add_flag("--refine", options->refine,
                "Then fit an articulated body to every re-estimated or rejected frame, from its "
                "exemplar and its sensor skeleton, and keep the fits that are accepted");
  app->add_option("--refine-accept", options->refineAccept,
                  "Accept a refined frame when the body explains its points (body), or when the "
                  "fitted skeleton passes the threshold by the measure (paper: a correct skeleton "
                  "rarely does, docs/fitting.md)")
      ->capture_default_str();
  app->add_flag("--no-cache", options->noCache, "Segment again and do not write the cache");
  addSegmentationFlags(app, options->segmentation);
  app->add_option("--out", options->out,
                  "Write the capture, with the re-estimated track added, to this folder");
  app->add_flag("--force", options->force, "Replace an existing --out folder");
  app->add_option("--report", options->report,
                  "Write a JSON report (summaries and per-frame results)");
  app->add_flag("-q,--quiet", options->quiet, "No progress on stderr");
  app->footer(kSessionParametersFooter);
  return {app, [options, app] { return runReestimate(*options, *app); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeReestimateCommand);

}  // namespace segue::cli
