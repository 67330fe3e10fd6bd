// segue smoothness <capture|session>...: the motion-graph paper §4.1's smoothness (mean DistMotion
// between consecutive frames) of the raw sensor track, the re-estimated track (when the capture has
// one, e.g. written by `segue reestimate --out`), the Kinect SDK's Holt filter of the raw
// track, and the ground truth where present.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "CaptureInputs.h"
#include "CliSupport.h"
#include "segue/analysis/HoltJointFilter.h"
#include "segue/analysis/Smoothness.h"
#include "segue/session/ParameterKeys.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "smoothness";

struct SmoothnessCommandOptions {
  std::vector<std::string> inputs;
  int window = parameter_defaults::kSimilarityWindow;
  bool json = false;
  bool quiet = false;
};

int runSmoothness(SmoothnessCommandOptions options, const CLI::App& app) {
  const ProgressReporter progress = stderrProgress(options.quiet || options.json);
  std::optional<ParameterSet> sessionParameters;
  auto loaded = loadCaptureInputs(options.inputs, progress, &sessionParameters);
  if (!loaded) return reportFailure(kCommand, loaded.status());
  if (sessionParameters && app.count("--window") == 0) {
    options.window = static_cast<int>(
        sessionParameters->getInt(parameter_keys::kSimilarityWindow, options.window));
  }
  SmoothnessOptions smoothnessOptions;
  smoothnessOptions.window = options.window;
  nlohmann::json report = nlohmann::json::array();
  for (const LoadedCapture& entry : *loaded) {
    const Capture& capture = *entry.capture;
    const SkeletonTrack* sensor = capture.track(TrackRole::Sensor);
    if (sensor == nullptr) {
      return reportFailure(kCommand,
                           Status(StatusCode::InvalidArgument,
                                  "capture '" + capture.name() + "' has no sensor track"));
    }
    auto holt = HoltJointFilter{}.run(*sensor);
    if (!holt) return reportFailure(kCommand, holt.status());
    const char* labels[] = {"raw sensor", "re-estimated", "holt filter (Kinect SDK defaults)",
                            "ground truth"};
    const SkeletonTrack* tracks[] = {sensor, capture.track(TrackRole::Reestimated), &*holt,
                                     capture.track(TrackRole::GroundTruth)};
    // Every track on the same frame pairs (those all of them define), so that the numbers
    // compare like with like.
    const auto results = smoothnessOnCommonPairs(tracks, smoothnessOptions);
    nlohmann::json entryJson = {{"capture", capture.name()}, {"window", options.window}};
    if (!options.json) std::printf("%s (window %d):\n", capture.name().c_str(), options.window);
    for (std::size_t r = 0; r < std::size(tracks); ++r) {
      if (tracks[r] == nullptr) continue;
      const Result<SmoothnessResult>& result = results[r];
      if (!result) {
        if (!options.json) {
          std::printf("  %-36s %s\n", labels[r], result.status().describe().c_str());
        }
        entryJson["tracks"][labels[r]] = {{"error", result.status().describe()}};
        continue;
      }
      if (!options.json) {
        std::printf("  %-36s %.5f m  (%lld pairs, %lld skipped)\n", labels[r],
                    result->meanDistMotion, static_cast<long long>(result->terms),
                    static_cast<long long>(result->skippedTerms));
      }
      entryJson["tracks"][labels[r]] = {{"mean_dist_motion_m", result->meanDistMotion},
                                        {"pairs", result->terms},
                                        {"skipped_pairs", result->skippedTerms}};
    }
    report.push_back(std::move(entryJson));
  }
  if (options.json) std::cout << report.dump(1) << "\n";
  return kExitOk;
}

Command makeSmoothnessCommand(CLI::App& parent) {
  auto options = std::make_shared<SmoothnessCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      kCommand, "Temporal smoothness of raw, re-estimated, Holt-filtered and true skeletons");
  app->add_option("inputs", options->inputs, "Captures or sessions")->required();
  app->add_option("--window", options->window,
                  "DistMotion window N; default: the session's similarity.window, else 5");
  app->add_flag("--json", options->json, "Print JSON instead of a table");
  app->add_flag("-q,--quiet", options->quiet, "No progress on stderr");
  app->footer(kSessionParametersFooter);
  return {app, [options, app] { return runSmoothness(*options, *app); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeSmoothnessCommand);

}  // namespace segue::cli
