// segue analyze <session|captures...> --out <folder>: the whole pipeline of the motion-graph paper
// on a session, written as a report folder: exemplar re-estimation (valid fractions before and
// after, error against the ground truth where there is one), smoothness of the raw,
// re-estimated, Holt-filtered and true skeletons (the paper's Figure 4 as a bar chart), the
// self-loop of every clip against its marked repetitions, and the motion graph.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "CaptureInputs.h"
#include "CliSupport.h"
#include "PersonClouds.h"
#include "SegmentationFlags.h"
#include "TrackSelection.h"
#include "segue/analysis/HoltJointFilter.h"
#include "segue/analysis/MotionGraphBuilder.h"
#include "segue/analysis/MotionGraphExport.h"
#include "segue/analysis/Smoothness.h"
#include "segue/render/Palette.h"
#include "segue/render/Plot.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/AtomicFile.h"

namespace segue::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr const char* kCommand = "analyze";

struct AnalyzeOptions {
  std::vector<std::string> inputs;
  std::string out;
  ExemplarReestimatorOptions reestimation;
  PersonSegmenterOptions segmentation;
  std::string pool = "capture";
  int window = parameter_defaults::kSimilarityWindow;
  double transitionThreshold = kDefaultTransitionThreshold;
  std::string loopRule = parameter_defaults::kSelfLoopRule;
  double loopThreshold = SelfLoopOptions{}.threshold;
  double minLoopSeconds = SelfLoopOptions{}.minLoopSeconds;
  double maxPeriodSeconds = SelfLoopOptions{}.maxPeriodSeconds;
  std::string graphTrack = "reestimated";  // or "sensor"
  bool noCache = false;
  bool noPlots = false;
  bool force = false;
  bool quiet = false;
};

// The first session given supplies what the command line left unsaid.
void applySessionParameters(const ParameterSet& p, const CLI::App& app, AnalyzeOptions& options) {
  const auto unset = [&app](const char* option) { return app.count(option) == 0; };
  namespace keys = parameter_keys;
  if (unset("--threshold")) {
    options.reestimation.thresholdMetres =
        p.getDouble(keys::kFitThreshold, options.reestimation.thresholdMetres);
  }
  if (unset("--window")) {
    options.window = static_cast<int>(p.getInt(keys::kSimilarityWindow, options.window));
  }
  if (unset("--transition-threshold")) {
    options.transitionThreshold =
        p.getDouble(keys::kTransitionThreshold, options.transitionThreshold);
  }
  if (unset("--loop-rule")) options.loopRule = p.getString(keys::kSelfLoopRule, options.loopRule);
  if (unset("--loop-threshold")) {
    options.loopThreshold = p.getDouble(keys::kSelfLoopThreshold, options.loopThreshold);
  }
  if (unset("--min-loop")) {
    options.minLoopSeconds = p.getDouble(keys::kSelfLoopMinSeconds, options.minLoopSeconds);
  }
  if (unset("--max-period")) {
    options.maxPeriodSeconds =
        p.getDouble(keys::kSelfLoopMaxPeriodSeconds, options.maxPeriodSeconds);
  }
}

Json number(double value) {
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

// Median interval between consecutive "repetition" markers, in frames; 0 when fewer than two.
double medianRepetitionFrames(const Capture& capture) {
  std::vector<std::int64_t> starts;
  for (const FrameMarker& marker : capture.markers()) {
    if (marker.label == "repetition") starts.push_back(marker.frame);
  }
  std::sort(starts.begin(), starts.end());
  std::vector<double> gaps;
  for (std::size_t k = 1; k < starts.size(); ++k)
    gaps.push_back(static_cast<double>(starts[k] - starts[k - 1]));
  if (gaps.empty()) return 0.0;
  std::sort(gaps.begin(), gaps.end());
  const std::size_t mid = gaps.size() / 2;
  return gaps.size() % 2 == 1 ? gaps[mid] : 0.5 * (gaps[mid - 1] + gaps[mid]);
}

// The rows of the smoothness figure, in the paper's order.
struct SmoothnessRow {
  const char* key;
  const char* label;
};
constexpr SmoothnessRow kSmoothnessRows[] = {{"raw", "raw sensor"},
                                             {"reestimated", "re-estimated"},
                                             {"holt", "Holt filter (Kinect SDK)"},
                                             {"truth", "ground truth"}};

struct CaptureAnalysis {
  Json json;
  std::array<double, 4> smoothness{NAN, NAN, NAN, NAN};  // by kSmoothnessRows
  std::int64_t smoothnessPairs = 0;  // the frame pairs every track's smoothness averages
  const CaptureReestimation* reestimation = nullptr;
};

Status writePlots(const std::vector<CaptureAnalysis>& analyses,
                  const std::vector<LoadedCapture>& loaded, double threshold,
                  const fs::path& folder, Json& figures) {
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) {
    return Status(StatusCode::IoError, "cannot create the plots folder: " + error.message(),
                  Location{.file = folder.string()});
  }
  render::BarChartData bars;
  for (std::size_t c = 0; c < loaded.size(); ++c) {
    bars.categories.push_back(loaded[c].capture->name() + " (" +
                              std::to_string(analyses[c].smoothnessPairs) + " pairs)");
  }
  for (std::size_t r = 0; r < std::size(kSmoothnessRows); ++r) {
    render::BarSeries series{.name = kSmoothnessRows[r].label, .values = {}, .colour = {}};
    bool any = false;
    for (const CaptureAnalysis& analysis : analyses) {
      series.values.push_back(analysis.smoothness[r]);
      any = any || std::isfinite(analysis.smoothness[r]);
    }
    if (any) bars.series.push_back(std::move(series));
  }
  render::PlotStyle style;
  style.title =
      "Smoothness: mean DistMotion(t, t+1), lower is smoother (motion-graph paper, Fig. 4)";
  style.yAxisTitle = "mean DistMotion (m)";
  for (const char* extension : {".svg", ".png"}) {
    const fs::path file = folder / (std::string("smoothness") + extension);
    SEGUE_RETURN_IF_ERROR(render::writeBarChart(bars, style, file));
    figures.push_back(fs::relative(file, folder.parent_path()).string());
  }

  render::BarChartData fractions;
  fractions.categories = bars.categories;
  // The frame-state palette: valid with the sensor's skeleton, passing after re-estimation,
  // rejected.
  render::BarSeries before{
      .name = "valid before", .values = {}, .colour = render::frameStateColour(FrameStatus::Valid)};
  render::BarSeries after{.name = "valid after",
                          .values = {},
                          .colour = render::frameStateColour(FrameStatus::Reestimated)};
  render::BarSeries rejected{
      .name = "rejected", .values = {}, .colour = render::frameStateColour(FrameStatus::Rejected)};
  bool anyReestimation = false;
  for (const CaptureAnalysis& analysis : analyses) {
    const CaptureReestimation* r = analysis.reestimation;
    anyReestimation = anyReestimation || r != nullptr;
    before.values.push_back(r ? r->summary.fractionValidBefore() : NAN);
    after.values.push_back(r ? r->summary.fractionValidAfter() : NAN);
    rejected.values.push_back(r ? r->summary.fractionRejected() : NAN);
  }
  if (!anyReestimation) return Status::ok();
  fractions.series = {before, after, rejected};
  render::PlotStyle fractionStyle;
  fractionStyle.title = "Frames whose skeleton fits its points (threshold " +
                        std::to_string(threshold).substr(0, 5) + " m)";
  fractionStyle.yAxisTitle = "fraction of frames";
  fractionStyle.yRange = render::PlotRange{0.0, 1.0};
  const fs::path fractionFile = folder / "valid-fractions.svg";
  SEGUE_RETURN_IF_ERROR(render::writeBarChart(fractions, fractionStyle, fractionFile));
  figures.push_back(fs::relative(fractionFile, folder.parent_path()).string());

  for (std::size_t c = 0; c < analyses.size(); ++c) {
    const CaptureReestimation* r = analyses[c].reestimation;
    if (r == nullptr) continue;
    const double fps = loaded[c].capture->fps();
    render::PlotSeries sensor{.name = "sensor skeleton", .x = {}, .y = {}};
    render::PlotSeries kept{.name = "after re-estimation", .x = {}, .y = {}};
    render::PlotSeries line{.name = "threshold", .x = {}, .y = {}};
    for (std::size_t f = 0; f < r->frames.size(); ++f) {
      const double t = static_cast<double>(f) / fps;
      sensor.x.push_back(t);
      sensor.y.push_back(r->frames[f].fitBefore);
      kept.x.push_back(t);
      kept.y.push_back(r->frames[f].status == FrameStatus::Rejected ? NAN : r->frames[f].fitAfter);
    }
    line.x = {0.0, sensor.x.empty() ? 0.0 : sensor.x.back()};
    line.y = {threshold, threshold};
    line.lineWidth = 1.0F;
    render::PlotStyle fitStyle;
    fitStyle.title = "Fit accuracy of " + r->captureName;
    fitStyle.xAxisTitle = "time (s)";
    fitStyle.yAxisTitle = "mean distance of the points to the nearest joint (m)";
    const render::PlotSeries curves[] = {sensor, kept, line};
    const fs::path file = folder / ("fit-" + r->captureName + ".svg");
    SEGUE_RETURN_IF_ERROR(render::writeLinePlot(curves, fitStyle, file));
    figures.push_back(fs::relative(file, folder.parent_path()).string());
  }
  return Status::ok();
}

std::string smoothnessCsv(const std::vector<CaptureAnalysis>& analyses,
                          const std::vector<LoadedCapture>& loaded) {
  std::ostringstream csv;
  csv << "capture,pairs";
  for (const SmoothnessRow& row : kSmoothnessRows)
    csv << "," << row.key << "_m";
  csv << "\n";
  csv.precision(6);
  for (std::size_t c = 0; c < analyses.size(); ++c) {
    csv << loaded[c].capture->name() << "," << analyses[c].smoothnessPairs;
    for (double value : analyses[c].smoothness) {
      csv << ",";
      if (std::isfinite(value)) csv << std::fixed << value;
    }
    csv << "\n";
  }
  return csv.str();
}

// The graph's options from the command line and the session; a usage error when they are bad.
Result<MotionGraphBuildOptions> graphOptionsOf(const AnalyzeOptions& options,
                                               const std::optional<ParameterSet>& session) {
  MotionGraphBuildOptions graph;
  if (session) {
    auto features = featureSpecFromSession(*session);
    if (!features) return features.status();
    graph.features = *features;
  }
  graph.transitions.window = options.window;
  graph.transitions.threshold = options.transitionThreshold;
  graph.loops.threshold = options.loopThreshold;
  graph.loops.minLoopSeconds = options.minLoopSeconds;
  graph.loops.maxPeriodSeconds = options.maxPeriodSeconds;
  const auto invalid = [](const std::string& what) {
    return Status(StatusCode::InvalidArgument, what);
  };
  if (options.pool != "capture" && options.pool != "session") {
    return invalid("--pool must be capture or session");
  }
  const auto rule = selfLoopRuleFromString(options.loopRule);
  if (!rule) return invalid("--loop-rule must be repetition or paper");
  graph.loops.rule = *rule;
  if (options.graphTrack != "reestimated" && options.graphTrack != "sensor") {
    return invalid("--graph-track must be reestimated or sensor");
  }
  SEGUE_RETURN_IF_ERROR(options.reestimation.validate());
  SEGUE_RETURN_IF_ERROR(options.segmentation.validate());
  SEGUE_RETURN_IF_ERROR(graph.validate());
  return graph;
}

Status createReportFolder(const fs::path& out, bool force) {
  if (fs::exists(out) && !force) {
    return Status(StatusCode::InvalidArgument, "already exists (use --force to replace its files)",
                  Location{.file = out});
  }
  std::error_code error;
  fs::create_directories(out, error);
  if (error) {
    return Status(StatusCode::IoError, "cannot create the report folder", Location{.file = out});
  }
  return Status::ok();
}

Json reestimationJson(const CaptureReestimation& r) {
  const auto& s = r.summary;
  Json entry = {{"valid", s.valid},
                {"exemplar", s.exemplar},
                {"reestimated", s.reestimated},
                {"rejected", s.rejected},
                {"no_points", s.noPoints},
                {"implausible_segmentation", s.implausibleSegmentation},
                {"fraction_valid_before", number(s.fractionValidBefore())},
                {"fraction_valid_after", number(s.fractionValidAfter())},
                {"fraction_rejected", number(s.fractionRejected())}};
  if (r.truth) {
    entry["truth_error_m"] = {
        {"sensor_accepted", number(r.truth->sensorAccepted.overallMetres)},
        {"reestimated_accepted", number(r.truth->reestimatedAccepted.overallMetres)},
        {"sensor_on_reestimated_frames", number(r.truth->sensorChanged.overallMetres)},
        {"reestimated_on_reestimated_frames", number(r.truth->reestimatedChanged.overallMetres)}};
  }
  return entry;
}

// Smoothness of the raw, re-estimated, Holt-filtered and true tracks of one capture, every
// track on the same frame pairs (those all of them define).
Status measureSmoothness(const Capture& capture, const SkeletonTrack* reestimated,
                         const SmoothnessOptions& options, CaptureAnalysis& analysis) {
  const SkeletonTrack* sensor = capture.track(TrackRole::Sensor);
  std::optional<SkeletonTrack> holt;
  if (sensor != nullptr) {
    auto filtered = HoltJointFilter{}.run(*sensor);
    if (!filtered) return filtered.status();
    holt.emplace(std::move(filtered).value());
  }
  const SkeletonTrack* tracks[] = {sensor, reestimated, holt ? &*holt : nullptr,
                                   capture.track(TrackRole::GroundTruth)};
  Json smooth = Json::object();
  const auto results = smoothnessOnCommonPairs(tracks, options);
  for (std::size_t r = 0; r < std::size(kSmoothnessRows); ++r) {
    if (tracks[r] == nullptr) continue;
    const Result<SmoothnessResult>& result = results[r];
    if (!result) {
      smooth[kSmoothnessRows[r].key] = {{"error", result.status().describe()}};
      continue;
    }
    analysis.smoothness[r] = result->meanDistMotion;
    analysis.smoothnessPairs = result->terms;
    smooth[kSmoothnessRows[r].key] = {{"mean_dist_motion_m", result->meanDistMotion},
                                      {"pairs", result->terms},
                                      {"skipped_pairs", result->skippedTerms}};
  }
  analysis.json["smoothness"] = std::move(smooth);
  return Status::ok();
}

// A clip's self-loop against the repetitions marked in its capture.
Json selfLoopJson(const MotionGraphBuild& graph, std::size_t clip, const Capture& capture,
                  double fps) {
  const double marked = medianRepetitionFrames(capture);
  Json loop = {{"marked_repetition_s", marked > 0.0 ? Json(marked / fps) : Json(nullptr)}};
  if (const auto& found = graph.loops[clip]) {
    loop["from_frame"] = found->from;
    loop["to_frame"] = found->to;
    loop["length_s"] = found->lengthSeconds;
    loop["cost_m"] = found->cost;
    if (marked > 0.0) loop["length_vs_marked"] = static_cast<double>(found->length) / marked;
  } else {
    loop["none"] = graph.loopStatus[clip].message();
  }
  return loop;
}

Json parametersJson(const AnalyzeOptions& options, const MotionGraphBuildOptions& graph,
                    bool graphOnReestimated) {
  return {{"fit_threshold_m", options.reestimation.thresholdMetres},
          {"fit_measure", toString(options.reestimation.measure)},
          {"exemplar_pool", options.pool},
          {"window", options.window},
          {"features", graph.features.describe()},
          {"transition_threshold_m", options.transitionThreshold},
          {"graph_track", graphOnReestimated ? "reestimated" : "sensor"},
          {"loop_rule", options.loopRule},
          {"loop_threshold_m", options.loopThreshold},
          {"min_loop_s", options.minLoopSeconds},
          {"segmentation", segmentationKey(options.segmentation, "sensor")}};
}

Json graphJson(const MotionGraph& graph, const PruneReport& pruning) {
  return {{"clips", graph.clips().size()},
          {"nodes", graph.nodeCount()},
          {"edges", graph.edgeCount()},
          {"self_loops", graph.edgeCount(EdgeKind::SelfLoop)},
          {"transitions", graph.edgeCount(EdgeKind::Transition)},
          {"kept_nodes", pruning.keptNodes},
          {"kept_edges", pruning.keptEdges},
          {"kept_frames", pruning.keptFrames},
          {"pruned_frames", pruning.prunedFrames}};
}

void printSummary(const std::vector<CaptureAnalysis>& analyses,
                  const std::vector<LoadedCapture>& loaded, const MotionGraph& graph,
                  const fs::path& out) {
  std::printf("%-28s %9s %9s %9s %9s %9s %9s %6s\n", "capture", "valid%", "after%", "raw_m",
              "reest_m", "holt_m", "truth_m", "pairs");
  const auto cell = [](double v, double scale) {
    char text[32];
    if (std::isfinite(v)) {
      std::snprintf(text, sizeof(text), "%9.3f", v * scale);
    } else {
      std::snprintf(text, sizeof(text), "%9s", "-");
    }
    return std::string(text);
  };
  for (std::size_t c = 0; c < analyses.size(); ++c) {
    const CaptureReestimation* r = analyses[c].reestimation;
    const auto& smooth = analyses[c].smoothness;
    std::printf("%-28s %s %s %s %s %s %s %6lld\n", loaded[c].capture->name().c_str(),
                cell(r ? r->summary.fractionValidBefore() : NAN, 100.0).c_str(),
                cell(r ? r->summary.fractionValidAfter() : NAN, 100.0).c_str(),
                cell(smooth[0], 1.0).c_str(), cell(smooth[1], 1.0).c_str(),
                cell(smooth[2], 1.0).c_str(), cell(smooth[3], 1.0).c_str(),
                static_cast<long long>(analyses[c].smoothnessPairs));
  }
  std::printf("motion graph: %d nodes, %d edges (%d self-loops, %d transitions); wrote %s\n",
              graph.nodeCount(), graph.edgeCount(), graph.edgeCount(EdgeKind::SelfLoop),
              graph.edgeCount(EdgeKind::Transition), out.string().c_str());
}

int runAnalyze(AnalyzeOptions options, const CLI::App& app) {
  const ProgressReporter progress = stderrProgress(options.quiet);
  std::optional<ParameterSet> sessionParameters;
  auto loaded = loadCaptureInputs(options.inputs, progress, &sessionParameters);
  if (!loaded) return reportFailure(kCommand, loaded.status());
  if (loaded->empty()) {
    return reportFailure(kCommand, Status(StatusCode::InvalidArgument, "no captures given"));
  }
  if (sessionParameters) applySessionParameters(*sessionParameters, app, options);
  options.reestimation.pool =
      options.pool == "session" ? ExemplarPool::Session : ExemplarPool::Capture;
  auto graphOptions = graphOptionsOf(options, sessionParameters);
  if (!graphOptions) {
    std::cerr << "segue analyze: " << graphOptions.status().describe() << "\n";
    return kExitUsageError;
  }
  const fs::path out(options.out);
  if (Status created = createReportFolder(out, options.force); !created) {
    return reportFailure(kCommand, created);
  }

  // 1. Exemplar re-estimation, when every capture has depth to fit against.
  const bool allDepth = std::all_of(loaded->begin(), loaded->end(), [](const LoadedCapture& e) {
    return e.capture->hasDepth() && e.capture->track(TrackRole::Sensor) != nullptr;
  });
  std::optional<ReestimationResult> reestimation;
  std::optional<PersonClouds> clouds;
  if (allDepth) {
    auto segmented =
        loadPersonClouds(*loaded, options.segmentation, !options.noCache, options.quiet, progress);
    if (!segmented) return reportFailure(kCommand, segmented.status());
    clouds.emplace(std::move(segmented).value());
    auto result = ExemplarReestimator(options.reestimation)
                      .run(reestimationInputs(*loaded, *clouds), progress);
    if (!result) return reportFailure(kCommand, result.status());
    reestimation.emplace(std::move(result).value());
  } else if (!options.quiet) {
    std::fprintf(stderr,
                 "segue analyze: not every capture has depth and a sensor skeleton; "
                 "re-estimation is skipped\n");
  }

  // 2. Smoothness of every track a capture has (and of the re-estimated one).
  std::vector<CaptureAnalysis> analyses(loaded->size());
  SmoothnessOptions smoothnessOptions;
  smoothnessOptions.window = options.window;
  std::vector<MotionGraphClipInput> clips;
  for (std::size_t c = 0; c < loaded->size(); ++c) {
    const Capture& capture = *(*loaded)[c].capture;
    CaptureAnalysis& analysis = analyses[c];
    analysis.json = {
        {"name", capture.name()}, {"frames", capture.frameCount()}, {"fps", capture.fps()}};
    const SkeletonTrack* reestimated = nullptr;
    if (reestimation) {
      analysis.reestimation = &reestimation->captures[c];
      reestimated = &analysis.reestimation->track;
      analysis.json["reestimation"] = reestimationJson(*analysis.reestimation);
    }
    if (Status s = measureSmoothness(capture, reestimated, smoothnessOptions, analysis); !s) {
      return reportFailure(kCommand, s);
    }
    const SkeletonTrack* graphTrack = reestimated != nullptr && options.graphTrack == "reestimated"
                                          ? reestimated
                                          : capture.track(TrackRole::Sensor);
    if (graphTrack == nullptr && !capture.tracks().empty()) graphTrack = &capture.tracks().front();
    clips.push_back({capture.name(), graphTrack, capture.fps()});
  }

  // 3. Self-loops and the motion graph, on the re-estimated skeletons where there are some.
  auto graph = buildMotionGraph(clips, *graphOptions, progress);
  if (!graph) return reportFailure(kCommand, graph.status());
  const bool graphOnReestimated = reestimation && options.graphTrack == "reestimated";
  graph->graph.parameters()["track"] = std::string(graphOnReestimated ? "reestimated" : "sensor");
  for (std::size_t c = 0; c < clips.size(); ++c)
    analyses[c].json["self_loop"] = selfLoopJson(*graph, c, *(*loaded)[c].capture, clips[c].fps);
  PruneReport pruning;
  const MotionGraph pruned = graph->graph.largestStronglyConnectedComponent(&pruning);
  for (Status written : {writeMotionGraphJson(pruned, out / "graph.json", &pruning),
                         writeMotionGraphGraphML(pruned, out / "graph.graphml"),
                         writeMotionGraphDot(pruned, out / "graph.dot")}) {
    if (!written) return reportFailure(kCommand, written);
  }

  // 4. The report, the tables and the figures.
  Json report;
  report["format"] = "segue.analysis_report";
  report["version"] = 1;
  report["parameters"] = parametersJson(options, *graphOptions, graphOnReestimated);
  Json captures = Json::array();
  for (CaptureAnalysis& analysis : analyses)
    captures.push_back(std::move(analysis.json));
  report["captures"] = std::move(captures);
  report["graph"] = graphJson(graph->graph, pruning);
  if (reestimation) {
    report["reestimation_search"] = {{"failing_frames", reestimation->search.queries},
                                     {"pool_pairs", reestimation->search.poolPairs},
                                     {"exact_scores", reestimation->search.exactScores},
                                     {"search_s", reestimation->search.searchSeconds},
                                     {"segmentation_s", clouds->seconds}};
  }
  Json files =
      Json::array({"report.json", "smoothness.csv", "graph.json", "graph.graphml", "graph.dot"});
  Status plotted = Status::ok();
  if (!options.noPlots) {
    plotted =
        writePlots(analyses, *loaded, options.reestimation.thresholdMetres, out / "plots", files);
  }
  report["files"] = files;
  // The tables first: a plot that cannot be written costs the plots only.
  if (Status s = writeFileAtomically(out / "smoothness.csv", smoothnessCsv(analyses, *loaded));
      !s) {
    return reportFailure(kCommand, s);
  }
  if (Status s = writeFileAtomically(out / "report.json", report.dump(1) + "\n"); !s) {
    return reportFailure(kCommand, s);
  }
  printSummary(analyses, *loaded, graph->graph, out);
  if (!plotted) {
    std::cerr << "segue analyze: the plots were not written: " << plotted.describe()
              << " (the tables are; --no-plots skips the plots)\n";
    return kExitDataError;
  }
  return kExitOk;
}

Command makeAnalyzeCommand(CLI::App& parent) {
  auto options = std::make_shared<AnalyzeOptions>();
  CLI::App* app = parent.add_subcommand(
      kCommand,
      "Run the whole pipeline (re-estimation, smoothness, self-loops, motion graph) and write a "
      "report folder with its figures");
  app->add_option("inputs", options->inputs, "A session (file or folder) or captures")->required();
  app->add_option("--out", options->out, "Report folder")->required();
  app->add_option("--threshold", options->reestimation.thresholdMetres,
                  "Fit threshold, metres (session: fit.threshold)")
      ->capture_default_str();
  app->add_option("--pool", options->pool, "Exemplars from the same capture or the session")
      ->capture_default_str();
  app->add_option("--window", options->window, "DistMotion window N (session: similarity.window)")
      ->capture_default_str();
  app->add_option("--transition-threshold", options->transitionThreshold,
                  "DistMotion below which two clips connect (session: transition.threshold)")
      ->capture_default_str();
  app->add_option("--loop-rule", options->loopRule, "Self-loop rule: repetition or paper")
      ->capture_default_str();
  app->add_option("--loop-threshold", options->loopThreshold, "Self-loop DistMotion threshold")
      ->capture_default_str();
  app->add_option("--min-loop", options->minLoopSeconds, "Shortest self-loop, seconds")
      ->capture_default_str();
  app->add_option("--max-period", options->maxPeriodSeconds,
                  "Repetition rule: longest repetition looked for, seconds")
      ->capture_default_str();
  app->add_option("--graph-track", options->graphTrack,
                  "Build self-loops and the graph on the re-estimated skeletons (the paper; "
                  "rejected frames are holes) or on the sensor's")
      ->capture_default_str();
  addSegmentationFlags(app, options->segmentation);
  app->add_flag("--no-cache", options->noCache, "Segment again and do not write the cache");
  app->add_flag("--no-plots", options->noPlots, "Write the tables only");
  app->add_flag("--force", options->force, "Write into an existing --out folder");
  app->add_flag("-q,--quiet", options->quiet, "No progress on stderr");
  app->footer(kSessionParametersFooter);
  return {app, [options, app] { return runAnalyze(*options, *app); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeAnalyzeCommand);

}  // namespace segue::cli
