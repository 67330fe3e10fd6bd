// segue corpus <folders | files | patterns>... --out F: the motion graph of a whole motion
// database. Every readable clip is taken (unusable ones are skipped with their reason), the
// all-pairs DistMotion field is computed in checkpointed blocks (a killed run resumes with the
// same command; under mpirun the blocks are shared among the ranks), and the folder receives the
// graph, every transition candidate, each clip's self-loop, the connectivity and an overview.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "../corpus/CorpusInputs.h"
#include "../corpus/CorpusOutputs.h"
#include "CliSupport.h"
#include "GraphSearchFlags.h"
#include "segue/corpus/CorpusAssembly.h"
#include "segue/corpus/CorpusCheckpoint.h"
#ifdef SEGUE_WITH_MPI
#include "../corpus/CorpusMpi.h"
#endif

namespace segue::cli {
namespace {

constexpr const char* kCommand = "corpus";

struct CorpusCommandOptions : GraphSearchFlags {
  CorpusCommandOptions() { maxPerPair = kDefaultCorpusEdgesPerPair; }
  std::vector<std::string> inputs;
  std::vector<std::string> lists;
  std::string out;
  bool allMinima = false;
  double coverage = 0.0;
  bool noPrune = false;
  std::int64_t overviewCells = CorpusOptions{}.overviewCells;
  double blockPairs = CorpusOptions{}.blockPairs;
  bool quiet = false;
};

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Result<CorpusOptions> corpusOptionsFrom(const CorpusCommandOptions& o) {
  auto settings = graphSearchSettings(o);
  if (!settings) return settings.status();
  CorpusOptions options;
  options.features = settings->features;
  options.transitions = settings->transitions;
  options.selfLoops = !o.noLoops;
  options.loops = settings->loops;
  options.overviewCells = o.overviewCells;
  options.blockPairs = o.blockPairs;
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (!(o.coverage >= 0.0 && o.coverage <= 1.0)) {
    return Status(StatusCode::InvalidArgument, "--coverage must be in 0 .. 1");
  }
  return options;
}

int runCorpus(const CorpusCommandOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  auto options = corpusOptionsFrom(o);
  if (!options) {
    std::cerr << "segue corpus: " << options.status().describe() << "\n";
    return kExitUsageError;
  }
#ifdef SEGUE_WITH_MPI
  MpiRanks ranks;
  if (Status joined = ranks.join(); !joined) return reportFailure(kCommand, joined);
  const bool root = ranks.rank() == 0;
#else
  const bool root = true;
#endif
  const ProgressReporter progress = stderrProgress(o.quiet || !root);

  auto sources = findCorpusSources(o.inputs, o.lists);
  if (!sources) return reportFailure(kCommand, sources.status());
  auto clips =
      loadCorpusClips(*sources, o.track, options->features, o.window, progress.stage(0.0, 0.05));
  if (!clips) return reportFailure(kCommand, clips.status());
  const double loadSeconds = secondsSince(started);
  if (root) {
    for (const SkippedClip& skipped : clips->skipped)
      std::cerr << "segue corpus: skipped " << skipped.file << ": " << skipped.reason << "\n";
  }
  if (clips->clips.empty()) {
    return reportFailure(
        kCommand, Status(StatusCode::InvalidArgument,
                         "no usable clip among " + std::to_string(sources->files.size()) +
                             " files (" + std::to_string(clips->skipped.size()) + " skipped)"));
  }

  auto plan = CorpusPlan::make(clips->clips, *options, corpusContentKey(clips->features));
  if (!plan) return reportFailure(kCommand, plan.status());
  const CorpusCheckpoint checkpoint(std::filesystem::path(o.out) / "checkpoints");
  if (root) {
    std::printf(
        "%zu clips, %lld frames (%zu files skipped, %lld ignored); %.3g frame pairs in %zu "
        "blocks\n",
        clips->clips.size(), static_cast<long long>(plan->totalFrames()), clips->skipped.size(),
        static_cast<long long>(sources->ignored), plan->totalFramePairs(), plan->blocks().size());
    std::fflush(stdout);
  }

  CorpusRunStats stats;
  const ProgressReporter blockProgress = progress.stage(0.05, 0.97);
#ifdef SEGUE_WITH_MPI
  auto blocks =
      ranks.size() > 1
          ? runCorpusBlocksOnRanks(ranks, *plan, clips->features, checkpoint, blockProgress, &stats)
          : runCorpusBlocks(*plan, clips->features, checkpoint, blockProgress, &stats);
#else
  auto blocks = runCorpusBlocks(*plan, clips->features, checkpoint, blockProgress, &stats);
#endif
  if (!blocks) {
    if (blocks.status().code() == StatusCode::Cancelled && root) {
      std::cerr << "segue corpus: stopped; finished blocks are kept in "
                << checkpoint.folder().string() << ": run the same command to go on\n";
      return kExitCancelled;
    }
    return reportFailure(kCommand, blocks.status());
  }
  if (!root) return kExitOk;  // rank 0 puts the result together

  if (stats.damaged > 0) {
    std::cerr << "segue corpus: " << stats.damaged
              << " damaged checkpoint(s) were computed again\n";
  }
  if (stats.otherRun > 0) {
    std::cerr << "segue corpus: " << stats.otherRun
              << " checkpoint(s) of another run (other clips or options) were replaced\n";
  }
  const auto assembling = std::chrono::steady_clock::now();
  const CorpusGraphOptions graph{
      .edges = o.allMinima ? TransitionMode::AllLocalMinima : TransitionMode::BestPair,
      .targetCoverage = o.coverage};
  auto result = assembleCorpus(*plan, *blocks, graph, progress.stage(0.97, 0.99));
  if (!result) return reportFailure(kCommand, result.status());
  CorpusRunReport report{.stats = stats,
                         .ignoredFiles = sources->ignored,
                         .loadSeconds = loadSeconds,
                         .assembleSeconds = secondsSince(assembling),
                         .totalSeconds = 0.0,
                         .prune = !o.noPrune,
                         .track = o.track};
#ifdef SEGUE_WITH_MPI
  report.ranks = ranks.size();
#endif
  report.totalSeconds = secondsSince(started);
  if (Status written = writeCorpusOutputs(o.out, *plan, *clips, *result, report); !written) {
    return reportFailure(kCommand, written);
  }
  progress.report(1.0, "corpus done");
  printCorpusSummary(*plan, *clips, *result, report);
  return kExitOk;
}

Command makeCorpusCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "corpus",
      "Build the motion graph of a whole motion database: every capture or skeleton file under "
      "the given folders, lists and patterns, their self-loops and transition candidates, in "
      "checkpointed blocks that a rerun resumes (and that ranks share under mpirun)");
  auto o = std::make_shared<CorpusCommandOptions>();
  app->add_option("inputs", o->inputs,
                  "Folders (searched recursively), capture or skeleton files, or quoted patterns "
                  "('data/*.csv'; ** crosses folders)");
  app->add_option("--list", o->lists,
                  "A text file naming one folder, file or pattern per line (relative to it)");
  app->add_option("--out", o->out,
                  "Output folder: corpus.json, graph.json/.graphml/.dot, transitions.csv, "
                  "loops.csv, overview.png/.npy, checkpoints/")
      ->required();
  addGraphSearchFlags(
      app, *o, "Transition candidates kept per clip pair: the cheapest local minima (0: all)");
  app->add_flag("--all-minima", o->allMinima,
                "Graph edges: every candidate, not only the best pair per clip pair");
  app->add_option("--coverage", o->coverage,
                  "Coverage mode: the best pair per clip pair, then the cheapest further "
                  "candidates until the largest strongly connected component holds this share of "
                  "the frames (0..1; 0: the paper's rule)")
      ->capture_default_str();
  app->add_flag("--no-prune", o->noPrune,
                "Write the whole graph, not its largest strongly connected component");
  app->add_option("--overview-cells", o->overviewCells,
                  "Overview picture: at most this many cells a side (min-pooled)")
      ->capture_default_str();
  app->add_option("--block-pairs", o->blockPairs,
                  "Frame pairs per checkpointed block (smaller: less lost to a kill)")
      ->capture_default_str();
  app->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  app->footer(
      "The graph edges and coverage are chosen from the checkpointed candidates: changing "
      "--all-minima, --coverage or --no-prune reuses every block.\nExit codes: 0 success, 1 no "
      "usable clip or unwritable output, 2 bad command line, 130 interrupted (the finished "
      "blocks are kept).");
  return {app, [o] {
            if (o->inputs.empty() && o->lists.empty()) {
              std::cerr << "segue corpus: give folders, files, patterns or --list\n";
              return static_cast<int>(kExitUsageError);
            }
            return runCorpus(*o);
          }};
}

SEGUE_REGISTER_COMMAND(makeCorpusCommand);

}  // namespace
}  // namespace segue::cli
