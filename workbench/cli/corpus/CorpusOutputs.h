#pragma once
// The output folder of `segue corpus`: corpus.json (the report), graph.json/.graphml/.dot,
// transitions.csv (every candidate), loops.csv (each clip's self-loop or why it has none), and
// overview.png/.npy (the min-pooled all-pairs field, clip boundaries marked), search-index.bin
// (every clip's pose features, for `segue search`). Each file is written atomically.

#include <filesystem>
#include <string>

#include "CorpusInputs.h"
#include "segue/corpus/CorpusAssembly.h"
#include "segue/corpus/CorpusCheckpoint.h"
#include "segue/corpus/CorpusOutput.h"

namespace segue::cli {

struct CorpusRunReport {
  CorpusRunStats stats;
  std::int64_t ignoredFiles = 0;
  double loadSeconds = 0.0;
  double assembleSeconds = 0.0;
  double totalSeconds = 0.0;
  bool prune = true;  // graph.json holds the largest strongly connected component
  std::string track;
  int ranks = 1;
};

Status writeCorpusOutputs(const std::filesystem::path& folder, const CorpusPlan& plan,
                          const CorpusClips& clips, const CorpusResult& result,
                          const CorpusRunReport& report);

// What the run found, on stdout.
void printCorpusSummary(const CorpusPlan& plan, const CorpusClips& clips,
                        const CorpusResult& result, const CorpusRunReport& report);

}  // namespace segue::cli
