// segue graph <session|captures...>: self-loops and transition edges of a set of captures, the
// motion graph they make (pruned to its largest strongly connected component) as JSON, GraphML
// and DOT; optionally a walk through it, stitched (and smoothed) into one animation, with the
// seam and smoothness metrics of that walk.

#include <charconv>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "CaptureInputs.h"
#include "CliSupport.h"
#include "GraphSearchFlags.h"
#include "TrackSelection.h"
#include "WalkAnimation.h"
#include "segue/analysis/GraphWalk.h"
#include "segue/analysis/MotionGraphBuilder.h"
#include "segue/analysis/MotionGraphExport.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/TransitionEdges.h"
#include "segue/analysis/WalkMetrics.h"
#include "segue/capture/NativeFormat.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/session/ParameterKeys.h"
#include "segue/session/Session.h"
#include "segue/util/AtomicFile.h"
#include "segue/util/MemoryBudget.h"

namespace segue::cli {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kCommand = "graph";

struct GraphOptions : GraphSearchFlags {
  std::vector<std::string> inputs;
  bool allMinima = false;
  double coverage = 0.0;
  bool noPrune = false;
  std::string out;
  std::string graphml;
  std::string dot;
  std::string npz;
  std::string walk;  // a segment count or a walk spec
  std::uint64_t seed = 1;
  int startNode = 0;
  std::string stitched;
  int smoothFrames = kDefaultSmoothedFrames;
  std::string walkReport;
  std::string bvh;
  std::string glb;
  WalkAnimationOptions animation;  // its folder empty: no animation
  bool quiet = false;
};

struct Clip {
  std::string name;
  std::shared_ptr<const Capture> capture;
  const SkeletonTrack* track = nullptr;
  LoadedCapture entry;
};

// Session parameters fill in what the command line did not say.
void applySessionParameters(const ParameterSet& p, const CLI::App& app, GraphOptions& o) {
  const auto unset = [&app](const char* option) { return app.count(option) == 0; };
  if (unset("--track")) o.track = p.getString("graph.track", o.track);
  if (unset("--window")) {
    o.window = static_cast<int>(
        p.getInt("graph.window", p.getInt(parameter_keys::kSimilarityWindow, o.window)));
  }
  if (unset("--threshold"))
    o.threshold = p.getDouble(parameter_keys::kTransitionThreshold, o.threshold);
  if (unset("--all-minima")) o.allMinima = p.getBool("graph.all_minima", o.allMinima);
  if (unset("--radius")) o.radius = static_cast<int>(p.getInt("graph.radius", o.radius));
  if (unset("--max-per-pair")) {
    o.maxPerPair = static_cast<int>(p.getInt("graph.max_per_pair", o.maxPerPair));
  }
  if (unset("--features")) {
    o.features = p.getStrings("graph.features",
                              p.getStrings(parameter_keys::kSimilarityFeatures, o.features));
  }
  if (unset("--feature-frame")) {
    o.featureFrame =
        p.getString("graph.feature_frame",
                    p.getString(parameter_keys::kSimilarityFeatureFrame, o.featureFrame));
  }
  if (unset("--no-loops")) o.noLoops = !p.getBool("graph.loops", !o.noLoops);
  if (unset("--loop-rule")) o.loopRule = p.getString(parameter_keys::kSelfLoopRule, o.loopRule);
  if (unset("--loop-threshold"))
    o.loopThreshold = p.getDouble(parameter_keys::kSelfLoopThreshold, o.loopThreshold);
  if (unset("--min-loop"))
    o.minLoopSeconds = p.getDouble(parameter_keys::kSelfLoopMinSeconds, o.minLoopSeconds);
  if (unset("--max-period")) {
    o.maxPeriodSeconds = p.getDouble(parameter_keys::kSelfLoopMaxPeriodSeconds, o.maxPeriodSeconds);
  }
  if (unset("--coverage")) o.coverage = p.getDouble(parameter_keys::kGraphCoverage, o.coverage);
  if (unset("--no-prune")) o.noPrune = !p.getBool("graph.prune", !o.noPrune);
  if (unset("--smooth-frames")) {
    o.smoothFrames = static_cast<int>(p.getInt(parameter_keys::kSmoothFrames, o.smoothFrames));
  }
}

// Sessions and captures, in the order given; clip names made unique.
Result<std::vector<Clip>> loadClips(GraphOptions& options, const CLI::App& app,
                                    const ProgressReporter& progress) {
  std::optional<ParameterSet> sessionParameters;
  auto loaded = loadCaptureInputs(options.inputs, progress, &sessionParameters);
  if (!loaded) return loaded.status();
  if (sessionParameters) applySessionParameters(*sessionParameters, app, options);
  std::vector<Clip> clips;
  for (const LoadedCapture& entry : *loaded)
    clips.push_back({entry.name, entry.capture, nullptr, entry});
  for (std::size_t c = 0; c < clips.size(); ++c) {
    for (std::size_t earlier = 0; earlier < c; ++earlier) {
      if (clips[earlier].name == clips[c].name) clips[c].name += "#" + std::to_string(c);
    }
    auto track = chooseTrack(*clips[c].capture, options.track);
    if (!track) return track.status();
    clips[c].track = *track;
  }
  return clips;
}

std::string fixed(double value, int decimals) {
  char text[48];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

// A track CSV (native format) when the path ends in .csv, else a native capture folder.
Status writeStitched(const SkeletonTrack& track, double fps, const std::filesystem::path& path) {
  if (path.extension() == ".csv") return exportTrackCsv(track, path);
  Capture capture("walk", fps);
  capture.addTrack(track);
  return writeNativeCapture(capture, path, NativeWriteOptions{.overwrite = true});
}

Json walkReport(const GraphWalk& walk, const MotionGraph& graph, const WalkMetrics& metrics,
                int smoothFrames) {
  Json segments = Json::array();
  for (const WalkSegment& s : walk.segments) {
    segments.push_back({{"clip", graph.clips()[static_cast<std::size_t>(s.clip)].name},
                        {"first_frame", s.firstFrame},
                        {"last_frame", s.lastFrame}});
  }
  Json seams = Json::array();
  for (const SeamMetrics& s : metrics.seams) {
    seams.push_back({{"frame", s.frame},
                     {"kind", toString(s.kind)},
                     {"edge_cost", s.edgeCost},
                     {"replaced_each_side", s.replacedEachSide},
                     {"joints_smoothed", s.jointsSmoothed},
                     {"jump_raw_m", s.jumpRaw},
                     {"jump_smoothed_m", s.jumpSmoothed},
                     {"max_bone_length_change_m", s.maxBoneLengthChange}});
  }
  return {{"walk", walk.describe(graph)},
          {"frames", walk.frameCount()},
          {"window", metrics.window},
          {"smooth_frames", smoothFrames},
          {"segments", segments},
          {"seams", seams},
          {"typical_step_m", metrics.typicalStep},
          {"smoothness_raw_m", metrics.smoothnessRaw},
          {"smoothness_smoothed_m", metrics.smoothnessSmoothed}};
}

int runWalk(const GraphOptions& options, const MotionGraph& graph, const std::vector<Clip>& clips,
            const FeatureSpec& spec) {
  Result<GraphWalk> walk = Status(StatusCode::InvalidArgument, "no walk");
  std::int64_t count = 0;
  const auto [end, error] =
      std::from_chars(options.walk.data(), options.walk.data() + options.walk.size(), count);
  if (error == std::errc() && end == options.walk.data() + options.walk.size()) {
    walk = randomGraphWalk(graph, {.segments = static_cast<int>(count),
                                   .seed = options.seed,
                                   .startNode = options.startNode});
  } else {
    walk = parseGraphWalk(options.walk, graph);
  }
  if (!walk) {
    std::cerr << "segue graph: --walk: " << walk.status().describe() << "\n";
    return walk.status().code() == StatusCode::InvalidArgument ? kExitUsageError : kExitDataError;
  }
  std::vector<const SkeletonTrack*> tracks;
  for (const Clip& clip : clips)
    tracks.push_back(clip.track);
  // The stitched walk is held twice (as cut and smoothed) and its CSV formatted in blocks: about
  // 40 bytes per joint and frame for each. A walk this machine cannot hold is refused first.
  const double joints = tracks.empty() || tracks.front() == nullptr
                            ? 25.0
                            : static_cast<double>(tracks.front()->jointCount());
  if (Status fits =
          checkMemoryFits(static_cast<double>(walk->frameCount()) * joints * 80.0,
                          "a stitched walk of " + std::to_string(walk->frameCount()) + " frames",
                          "ask for fewer segments (--walk N)");
      !fits) {
    return reportFailure(kCommand, fits);
  }
  StitchOptions stitch;
  stitch.smoothing.replacedFrames = options.smoothFrames;
  auto stitched = stitchGraphWalk(*walk, graph, tracks, stitch);
  if (!stitched) return reportFailure(kCommand, stitched.status());
  auto metrics = measureStitchedWalk(*stitched, *walk, spec, options.window);
  if (!metrics) return reportFailure(kCommand, metrics.status());

  std::cout << "walk: " << walk->describe(graph) << " (" << walk->frameCount() << " frames)\n";
  for (const SeamMetrics& seam : metrics->seams) {
    std::cout << "  seam after frame " << seam.frame << " (" << toString(seam.kind) << ", cost "
              << fixed(seam.edgeCost, 3) << "): jump " << fixed(seam.jumpRaw, 3) << " m -> "
              << fixed(seam.jumpSmoothed, 3) << " m, " << seam.replacedEachSide
              << " frames smoothed each side (" << seam.jointsSmoothed << " joints)\n";
  }
  std::cout << "  typical step " << fixed(metrics->typicalStep, 4) << " m; smoothness "
            << fixed(metrics->smoothnessRaw, 4) << " m raw, "
            << fixed(metrics->smoothnessSmoothed, 4) << " m smoothed\n";

  const double fps = graph.clips()[static_cast<std::size_t>(walk->segments.front().clip)].fps;
  if (!options.stitched.empty()) {
    if (Status s = writeStitched(stitched->smoothed, fps, options.stitched); !s) {
      return reportFailure(kCommand, s);
    }
  }
  if (!options.walkReport.empty()) {
    const std::string text =
        walkReport(*walk, graph, *metrics, options.smoothFrames).dump(2) + "\n";
    if (Status s = writeFileAtomically(options.walkReport, text); !s) {
      return reportFailure(kCommand, s);
    }
  }
  if (!options.animation.folder.empty()) {
    std::vector<WalkAnimationClip> animationClips;
    for (const Clip& clip : clips)
      animationClips.push_back({clip.name, clip.entry, clip.track});
    if (const int code = runWalkAnimation(options.animation, options.inputs, *walk, graph, stitch,
                                          animationClips);
        code != kExitOk) {
      return code;
    }
  }
  // The smoothed walk as BVH and as glTF, through their exporter plugins.
  for (const std::string& file : {options.bvh, options.glb}) {
    if (file.empty()) continue;
    const CaptureExporter* exporter = processPluginRegistry().exporterFor(file);
    if (exporter == nullptr) {
      return reportFailure(kCommand, Status(StatusCode::Unsupported,
                                            "no installed exporter writes this file; the walk was "
                                            "not written to it (use --stitched for CSV)",
                                            Location{.file = file}));
    }
    Capture capture("walk", fps);
    capture.addTrack(stitched->smoothed);
    if (Status s = exporter->write(capture, &capture.tracks().front(), file, {}); !s) {
      return reportFailure(kCommand, s);
    }
  }
  return kExitOk;
}

int runGraph(GraphOptions options, const CLI::App& app) {
  // One bar that only rises: reading the captures, then the graph.
  const ProgressReporter progress = stderrProgress(options.quiet);
  auto clips = loadClips(options, app, progress.stage(0.0, 0.1));
  if (!clips) return reportFailure(kCommand, clips.status());
  if (clips->empty()) {
    return reportFailure(kCommand, Status(StatusCode::InvalidArgument, "no captures given"));
  }

  auto settings = graphSearchSettings(options);
  Status valid = settings.status();
  if (valid) valid = ConnectionSmoothingOptions{options.smoothFrames}.validate();
  if (valid && !options.animation.folder.empty()) valid = validate(options.animation);
  if (valid && options.walk.empty() &&
      !(options.stitched.empty() && options.walkReport.empty() && options.bvh.empty() &&
        options.glb.empty() && options.animation.folder.empty())) {
    valid = Status(StatusCode::InvalidArgument,
                   "--stitched, --walk-report, --bvh, --glb and an animation need --walk");
  }
  if (!valid) {
    std::cerr << "segue graph: " << valid.describe() << "\n";
    return kExitUsageError;
  }

  std::vector<MotionGraphClipInput> inputs;
  for (const Clip& clip : *clips)
    inputs.push_back({clip.name, clip.track, clip.capture->fps()});
  MotionGraphBuildOptions build;
  build.features = settings->features;
  build.transitions = settings->transitions;
  build.transitions.mode =
      options.allMinima ? TransitionMode::AllLocalMinima : TransitionMode::BestPair;
  build.selfLoops = !options.noLoops;
  build.loops = settings->loops;
  build.targetCoverage = options.coverage;
  auto made = buildMotionGraph(inputs, build, progress.stage(0.1, 1.0));
  if (!made) return reportFailure(kCommand, made.status());
  for (std::size_t c = 0; c < inputs.size() && !options.noLoops; ++c) {
    if (!made->loopStatus[c]) {
      std::cerr << "segue graph: no self-loop in '" << inputs[c].name
                << "': " << made->loopStatus[c].message() << "\n";
    } else if (made->loops[c] && !made->loops[c]->note.empty()) {
      std::cerr << "segue graph: self-loop of '" << inputs[c].name << "': " << made->loops[c]->note
                << "\n";
    }
  }
  MotionGraph& built = made->graph;
  auto& parameters = built.parameters();
  parameters["loop_rule"] = options.loopRule;
  parameters["pruned"] = !options.noPrune;
  parameters["track"] = options.track.empty() ? std::string("default") : options.track;

  PruneReport report;
  const MotionGraph largest = built.largestStronglyConnectedComponent(&report);
  const MotionGraph& graph = options.noPrune ? built : largest;
  const PruneReport* pruning = options.noPrune ? nullptr : &report;
  std::cout << clips->size() << " clips; " << built.edgeCount(EdgeKind::SelfLoop) << " self-loops, "
            << built.edgeCount(EdgeKind::Transition) << " transitions; graph of "
            << built.nodeCount() << " nodes, " << built.edgeCount() << " edges\n";
  const GraphConnectivity connectivity = connectivityOf(built, largest);
  std::printf(
      "largest strongly connected component: %lld of %lld frames (%.1f %%), %d of %d clips, %d "
      "self-loops and %d transitions; their DistMotion mean %.3f, median %.3f, 90th percentile "
      "%.3f, max %.3f\n",
      static_cast<long long>(connectivity.sccFrames), static_cast<long long>(connectivity.frames),
      100.0 * connectivity.frameShare(), connectivity.sccClips, connectivity.clips,
      connectivity.sccSelfLoops, connectivity.sccTransitions, connectivity.costMean,
      connectivity.costMedian, connectivity.costP90, connectivity.costMax);
  if (options.coverage > 0.0) {
    std::printf("coverage mode: %lld best-pair transitions and %lld further local minima%s\n",
                static_cast<long long>(made->bestPairTransitions),
                static_cast<long long>(made->addedTransitions),
                made->coverageReached ? ""
                                      : "; every minimum below the threshold is in and the "
                                        "target is not reached (raise --threshold)");
  }
  if (pruning != nullptr) {
    std::cout << "kept the largest strongly connected component: " << report.keptNodes << " nodes, "
              << report.keptEdges << " edges, " << report.keptFrames << " frames; pruned "
              << report.prunedNodes.size() << " nodes (" << report.prunedFrames << " frames), "
              << report.prunedEdges << " edges\n";
  }
  if (!options.out.empty()) {
    if (Status s = writeMotionGraphJson(graph, options.out, pruning, &connectivity); !s) {
      return reportFailure(kCommand, s);
    }
  }
  if (!options.graphml.empty()) {
    if (Status s = writeMotionGraphGraphML(graph, options.graphml); !s) {
      return reportFailure(kCommand, s);
    }
  }
  if (!options.dot.empty()) {
    if (Status s = writeMotionGraphDot(graph, options.dot); !s) return reportFailure(kCommand, s);
  }
  if (!options.npz.empty()) {
    if (Status s = writeMotionGraphArchive(graph, options.npz); !s) {
      return reportFailure(kCommand, s);
    }
  }
  if (graph.empty()) {
    return reportFailure(kCommand,
                         Status(StatusCode::InvalidArgument,
                                "the motion graph has no cycle, so no walk can go on: nothing "
                                "is left after pruning (raise --threshold or use --all-minima)"));
  }
  if (options.walk.empty()) return kExitOk;
  return runWalk(options, graph, *clips, settings->features);
}

// The flags that build the graph, shared by graph and animate.
void addGraphBuildFlags(CLI::App* app, const std::shared_ptr<GraphOptions>& o) {
  app->add_option("inputs", o->inputs, "A session (file or folder) or captures")->required();
  addGraphSearchFlags(app, *o, "Keep the cheapest K edges per clip pair (0: all)");
  app->add_flag("--all-minima", o->allMinima,
                "Every local minimum below the threshold, not only the best pair per clip pair");
  app->add_option("--coverage", o->coverage,
                  "Coverage mode: the paper's best pair per clip pair, then the cheapest further "
                  "local minima until the largest strongly connected component holds this share "
                  "of the frames (0..1; 0: the paper's rule)")
      ->capture_default_str();
  app->add_flag("--no-prune", o->noPrune,
                "Keep every node (no strongly connected component pruning)");
}

void addWalkFlags(CLI::App* app, const std::shared_ptr<GraphOptions>& o) {
  app->add_option("--seed", o->seed, "Random walk seed")->capture_default_str();
  app->add_option("--start-node", o->startNode, "Random walk start node")->capture_default_str();
  app->add_option("--stitched", o->stitched,
                  "Write the stitched walk: a track CSV (.csv) or a native capture folder");
  app->add_option("--smooth-frames", o->smoothFrames,
                  "Frames replaced by the spline on each side of a seam (0: off)")
      ->capture_default_str();
  app->add_option("--walk-report", o->walkReport,
                  "Write the walk's seam and smoothness metrics (JSON)");
  app->add_option("--bvh", o->bvh, "Write the stitched walk as BVH (needs a BVH exporter)");
  app->add_option("--glb", o->glb,
                  "Write the stitched walk as a glTF 2.0 skinned skeleton animation (.glb)");
}

// What graph and animate end with: --quiet, the footer, and the run.
Command finishGraphCommand(CLI::App* app, const std::shared_ptr<GraphOptions>& o) {
  app->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  app->footer(std::string(kSessionParametersFooter) +
              "\nExit codes: 0 success, 1 unreadable data or an empty graph, 2 bad command "
              "line, 130 interrupted.");
  return {app, [o, app] {
            o->animation.quiet = o->quiet;
            return runGraph(*o, *app);
          }};
}

Command makeGraphCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "graph",
      "Build the motion graph of captures: self-loops, transition edges (DistMotion below a "
      "threshold), pruned to its largest strongly connected component; optionally stitch a "
      "walk through it");
  auto o = std::make_shared<GraphOptions>();
  addGraphBuildFlags(app, o);
  app->add_option("--out", o->out, "Motion graph JSON (docs/motion-graph.md)")->required();
  app->add_option("--graphml", o->graphml, "Also write GraphML");
  app->add_option("--dot", o->dot, "Also write Graphviz DOT");
  app->add_option("--npz", o->npz, "Also write the graph as NumPy arrays (docs/python.md)");
  app->add_option("--walk", o->walk,
                  "A walk: a segment count (random walk) or clip:first-last,clip:first-last,...");
  addWalkFlags(app, o);
  addWalkAnimationFlags(app, o->animation, true);
  return finishGraphCommand(app, o);
}

Command makeAnimateCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "animate",
      "Play the captured person's point clouds along a walk through the motion graph: posed "
      "onto the smoothed skeleton at every seam, written as a PLY per frame with a report of "
      "seam jumps (and, for synthetic captures, the distance to the true body)");
  auto o = std::make_shared<GraphOptions>();
  addGraphBuildFlags(app, o);
  app->add_option("--walk", o->walk,
                  "A walk: a segment count (random walk) or clip:first-last,clip:first-last,...")
      ->required();
  app->add_option("--out", o->animation.folder,
                  "Folder for the animation: frame_NNNNNN.ply and report.json")
      ->required();
  app->add_option("--graph-out", o->out, "Also write the motion graph JSON");
  addWalkFlags(app, o);
  addWalkAnimationFlags(app, o->animation, false);
  return finishGraphCommand(app, o);
}

SEGUE_REGISTER_COMMAND(makeGraphCommand);
SEGUE_REGISTER_COMMAND(makeAnimateCommand);

}  // namespace
}  // namespace segue::cli
