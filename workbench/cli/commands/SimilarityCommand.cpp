// segue similarity <capture> [<capture2>]: the DistMotion matrix (the motion-graph paper eq. 3) of
// one capture against itself or against a second one, as float32 .npy, optionally a heatmap figure
// and the self-loops both rules find. Clips too large to hold N x N are computed in tiles into
// a min-pooled overview (--overview K) in constant memory.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "TrackSelection.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/SimilarityArchive.h"
#include "segue/analysis/SimilarityOverview.h"
#include "segue/capture/FrameRange.h"
#include "segue/render/Heatmap.h"
#include "segue/session/Session.h"
#include "segue/util/NpyWriter.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "similarity";

struct SimilarityCommandOptions {
  std::vector<std::string> inputs;
  std::string track;  // role or name; empty: re-estimated, else sensor, else the first
  int window = parameter_defaults::kSimilarityWindow;
  std::vector<std::string> features;  // landmark names; empty: the default five
  std::string frame = parameter_defaults::kSimilarityFeatureFrame;
  std::string out;
  std::string png;
  std::int64_t overview = 0;  // 0: the full matrix
  int tileSize = SimilarityOptions{}.tileSize;
  bool loops = false;
  double loopThreshold = SelfLoopOptions{}.threshold;
  double minLoopSeconds = SelfLoopOptions{}.minLoopSeconds;
  double maxPeriodSeconds = SelfLoopOptions{}.maxPeriodSeconds;
  std::string frames;        // of the first capture
  std::string secondFrames;  // of the second
  bool quiet = false;
};

struct Clip {
  Capture capture;
  PoseFeatures features;
  std::int64_t firstFrame = 0;  // of the source capture: where --frames starts
};

Result<Clip> loadClip(const std::string& input, const std::string& track, const FeatureSpec& spec,
                      const std::string& frames, const std::string& flag) {
  Result<Capture> capture = openCapture(input);
  if (!capture) return capture.status();
  std::int64_t firstFrame = 0;
  if (!frames.empty()) {
    auto range = parseFrameRange(frames, capture->frameCount(), flag);
    if (!range) return Status(range.status()).within(Location{.file = input});
    firstFrame = range->first;
    capture = captureFrames(*capture, *range);
    if (!capture) return capture.status();
  }
  Result<const SkeletonTrack*> chosen = chooseTrack(*capture, track);
  if (!chosen) return chosen.status();
  Result<PoseFeatures> features = PoseFeatures::extract(**chosen, spec);
  if (!features) {
    Status status = features.status();
    return status.within(Location{.file = input});
  }
  features->setName(capture->name());
  return Clip{std::move(capture).value(), std::move(features).value(), firstFrame};
}

// A matrix to write: the full DistMotion or its overview.
struct Picture {
  std::vector<float> values;
  std::int64_t rows = 0;
  std::int64_t cols = 0;
  std::int64_t blockRows = 1;  // frames per cell
  std::int64_t blockCols = 1;
};

void printSummary(const Picture& picture, std::int64_t frameRows, std::int64_t frameCols, bool self,
                  double seconds) {
  float lowest = INFINITY;
  float highest = -INFINITY;
  std::int64_t defined = 0;
  for (const float v : picture.values) {
    if (std::isnan(v)) continue;
    lowest = std::min(lowest, v);
    highest = std::max(highest, v);
    ++defined;
  }
  // Self-similarity computes the tiles on and above the diagonal only: about half the pairs.
  const double pairs = static_cast<double>(frameRows) * static_cast<double>(frameCols);
  std::printf("DistMotion %lld x %lld frames%s: %.3g frame pairs in %.3f s (%.3g pairs/s%s)\n",
              static_cast<long long>(frameRows), static_cast<long long>(frameCols),
              self ? " (self-similarity)" : "", pairs, seconds, pairs / seconds,
              self ? ", counting the mirrored half" : "");
  if (picture.blockRows > 1 || picture.blockCols > 1) {
    std::printf("overview %lld x %lld cells of %lld x %lld frames, each the block minimum\n",
                static_cast<long long>(picture.rows), static_cast<long long>(picture.cols),
                static_cast<long long>(picture.blockRows),
                static_cast<long long>(picture.blockCols));
  }
  if (defined > 0) {
    std::printf("defined values: %lld, range %.4f .. %.4f m\n", static_cast<long long>(defined),
                static_cast<double>(lowest), static_cast<double>(highest));
  }
}

// --out by its extension: NumPy arrays with the frames each row and column stands for (.npz),
// or the bare matrix (.npy).
Status writeMatrix(const SimilarityCommandOptions& options, const Picture& picture,
                   const Clip& first, const Clip* second) {
  std::string extension = std::filesystem::path(options.out).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".npz") {
    return writeNpyFloat32(options.out, picture.values, picture.rows, picture.cols);
  }
  const Clip& columns = second != nullptr ? *second : first;
  SimilarityArchive archive;
  archive.distances = picture.values;
  archive.rows = picture.rows;
  archive.cols = picture.cols;
  archive.rowFrames = first.features.frameCount();
  archive.colFrames = columns.features.frameCount();
  archive.blockRows = picture.blockRows;
  archive.blockCols = picture.blockCols;
  archive.window = options.window;
  archive.fps = first.capture.fps();
  archive.rowCapture = first.capture.name();
  archive.colCapture = columns.capture.name();
  archive.rowFirstFrame = first.firstFrame;
  archive.colFirstFrame = columns.firstFrame;
  return writeSimilarityArchive(archive, options.out);
}

int runSimilarity(const SimilarityCommandOptions& options) {
  const ProgressReporter progress = stderrProgress(options.quiet);
  if (options.inputs.size() > 2) {
    std::cerr << "segue similarity: give one capture (self-similarity) or two\n";
    return kExitUsageError;
  }
  if (options.loops && options.inputs.size() != 1) {
    std::cerr << "segue similarity: --loops needs a single capture\n";
    return kExitUsageError;
  }
  // A bad flag is a bad command line (exit 2, as in every command), found before any loading.
  SimilarityOptions similarity;
  similarity.window = options.window;
  similarity.tileSize = options.tileSize;
  Status valid = similarity.validate();
  Result<FeatureSpec> spec = featureSpecFrom(options.features, options.frame, "--frame");
  if (valid && !spec) valid = spec.status();
  if (!valid) {
    std::cerr << "segue similarity: " << valid.describe() << "\n";
    return kExitUsageError;
  }
  if (!options.secondFrames.empty() && options.inputs.size() != 2) {
    std::cerr << "segue similarity: --frames-b is for the second capture; give two\n";
    return kExitUsageError;
  }
  Result<Clip> first =
      loadClip(options.inputs[0], options.track, *spec, options.frames, "--frames");
  if (!first) return reportFailure(kCommand, first.status());
  std::unique_ptr<Clip> second;
  if (options.inputs.size() == 2) {
    Result<Clip> loaded =
        loadClip(options.inputs[1], options.track, *spec, options.secondFrames, "--frames-b");
    if (!loaded) return reportFailure(kCommand, loaded.status());
    second = std::make_unique<Clip>(std::move(loaded).value());
  }
  const PoseFeatures& a = first->features;
  const PoseFeatures& b = second ? second->features : a;  // the same object: self-similarity

  const auto start = std::chrono::steady_clock::now();
  Picture picture;
  if (options.overview > 0) {
    Result<SimilarityOverview> overview =
        computeSimilarityOverview(a, b, similarity, options.overview, progress);
    if (!overview) return reportFailure(kCommand, overview.status());
    picture = {overview->values(), overview->cellRows(), overview->cellCols(),
               overview->blockRows(), overview->blockCols()};
  } else {
    Result<SimilarityMatrix> matrix = computeSimilarityMatrix(a, b, similarity, progress);
    if (!matrix) {
      Status status = matrix.status();
      if (status.code() == StatusCode::InvalidArgument &&
          status.message().find("tiles") != std::string::npos) {
        status = Status(status.code(), status.message() + " (use --overview K)");
      }
      return reportFailure(kCommand, status);
    }
    picture = {std::move(matrix->values()), matrix->rows(), matrix->cols(), 1, 1};
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (Status written = writeMatrix(options, picture, *first, second.get()); !written) {
    return reportFailure(kCommand, written);
  }
  printSummary(picture, a.frameCount(), b.frameCount(), !second, seconds);

  std::vector<render::HeatmapMark> marks;
  if (options.loops) {
    for (const SelfLoopRule rule : {SelfLoopRule::Repetition, SelfLoopRule::Paper}) {
      SelfLoopOptions loopOptions;
      loopOptions.rule = rule;
      loopOptions.window = options.window;
      loopOptions.threshold = options.loopThreshold;
      loopOptions.minLoopSeconds = options.minLoopSeconds;
      loopOptions.maxPeriodSeconds = options.maxPeriodSeconds;
      loopOptions.tileSize = options.tileSize;
      Result<SelfLoop> loop = detectSelfLoop(a, first->capture.fps(), loopOptions, progress);
      if (!loop) {
        if (loop.status().code() == StatusCode::Cancelled) {
          return reportFailure(kCommand, loop.status());
        }
        std::printf("self-loop (%s rule): none: %s\n", toString(rule),
                    loop.status().message().c_str());
        continue;
      }
      const std::string period =
          loop->periodFrames > 0
              ? ", period " + std::to_string(static_cast<long long>(loop->periodFrames)) + " frames"
              : "";
      std::printf(
          "self-loop (%s rule): frame %lld -> %lld, %lld frames (%.3f s), DistMotion %.4f, "
          "W*DistMotion %.3g%s\n",
          toString(rule), static_cast<long long>(loop->from + first->firstFrame),
          static_cast<long long>(loop->to + first->firstFrame),
          static_cast<long long>(loop->length), loop->lengthSeconds,
          static_cast<double>(loop->cost), loop->weightedCost, period.c_str());
      if (!loop->note.empty()) std::printf("  note: %s\n", loop->note.c_str());
      // The repetition loop as a self-loop mark, the paper's as a highlight, at (p, q).
      marks.push_back({loop->to / picture.blockRows, loop->from / picture.blockCols,
                       rule == SelfLoopRule::Repetition ? render::HeatmapMarkKind::SelfLoop
                                                        : render::HeatmapMarkKind::Highlight});
    }
  }
  if (!options.png.empty()) {
    render::HeatmapStyle style;
    style.title = "DistMotion, " + first->capture.name() + " x " +
                  (second ? second->capture.name() : first->capture.name()) +
                  " (N = " + std::to_string(options.window) + ")";
    if (picture.blockRows > 1 || picture.blockCols > 1) {
      style.rowAxisTitle = "frame i / " + std::to_string(picture.blockRows);
      style.colAxisTitle = "frame j / " + std::to_string(picture.blockCols);
      style.legendTitle = "block minimum of DistMotion";
    }
    style.marks = marks;
    if (Status drawn =
            render::writeHeatmap(picture.values, picture.rows, picture.cols, style, options.png);
        !drawn) {
      return reportFailure(kCommand, drawn);
    }
  }
  return kExitOk;
}

Command makeSimilarityCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("similarity",
                                        "DistMotion matrix (the motion-graph paper eq. 3) of a "
                                        "capture against itself or a second capture, as "
                                        "float32 .npy; NaN where the window leaves a clip");
  auto o = std::make_shared<SimilarityCommandOptions>();
  app->add_option("captures", o->inputs, "One capture (self-similarity) or two")->required();
  app->add_option("--track", o->track,
                  "Skeleton track: a role (sensor, reestimated, truth) or a track name "
                  "[default: reestimated, else sensor]");
  app->add_option("--window", o->window, "DistMotion window N (2N frames)")->capture_default_str();
  app->add_option("--features", o->features,
                  "Feature landmarks, comma-separated [default: "
                  "Head,HandLeft,HandRight,FootLeft,FootRight]")
      ->delimiter(',');
  app->add_option("--frame", o->frame, "Feature frame: root (hip-relative) or camera")
      ->capture_default_str();
  app->add_option(
         "--out", o->out,
         "Output .npy (float32, rows = first capture's frames) or .npz (the matrix with the "
         "frames of each row and column, docs/python.md)")
      ->required();
  app->add_option("--png", o->png, "Also write a heatmap figure (.png, .svg or .pdf)");
  app->add_option("--overview", o->overview,
                  "Compute in tiles and keep a min-pooled overview of at most K x K cells "
                  "(constant memory; for long captures)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{65536}));
  app->add_option("--tile", o->tileSize, "Tile edge, frames")->capture_default_str();
  app->add_flag("--loops", o->loops,
                "Also find the self-loop by the repetition rule and by the paper's rule");
  app->add_option("--loop-threshold", o->loopThreshold, "Self-loop DistMotion threshold, metres")
      ->capture_default_str();
  app->add_option("--max-period", o->maxPeriodSeconds,
                  "Repetition rule: longest repetition looked for, seconds")
      ->capture_default_str();
  app->add_option("--min-loop", o->minLoopSeconds, "Shortest self-loop, seconds")
      ->capture_default_str();
  app->add_option("--frames", o->frames,
                  "Only frames first:last of the first capture, inclusive (also first: and "
                  ":last); the .npz's row_frames keep the capture's numbering");
  app->add_option("--frames-b", o->secondFrames, "Only frames first:last of the second capture");
  app->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  app->footer(
      "Exit codes: 0 success, 1 unreadable or unusable data, 2 bad command line, "
      "130 interrupted.");
  return {app, [o] { return runSimilarity(*o); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeSimilarityCommand);

}  // namespace segue::cli
