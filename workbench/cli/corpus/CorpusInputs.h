#pragma once
// What `segue corpus` reads: every capture or skeleton file that folders, list files and glob
// patterns name, recursively, and the clips made of them. A file no importer reads is ignored
// (counted); one an importer claims but that cannot be used (truncated, no skeleton, too short)
// is skipped with its reason, and the run goes on.

#include <filesystem>
#include <string>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/corpus/CorpusPlan.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue::cli {

struct CorpusSources {
  std::vector<std::filesystem::path> files;  // captures and skeleton files, sorted, no repeats
  std::int64_t ignored = 0;                  // files no importer reads
};

struct SkippedClip {
  std::string file;
  std::string reason;
};

struct CorpusClips {
  std::vector<CorpusClip> clips;
  std::vector<PoseFeatures> features;  // by clip
  std::vector<std::string> files;      // by clip
  std::vector<SkippedClip> skipped;
};

// `inputs`: folders (searched recursively), capture or skeleton files, and glob patterns (`*`,
// `?`, `[...]`; `**` crosses folders); `lists`: text files naming one input per line (relative to
// the list's folder; blank lines and lines starting with # are skipped). An input that does not
// exist is an error naming it.
Result<CorpusSources> findCorpusSources(const std::vector<std::string>& inputs,
                                        const std::vector<std::string>& lists);

// Opens every source, picks its track (`track` as --track takes it) and extracts its features;
// clips are named by their path relative to the common folder of the sources. A clip shorter
// than the DistMotion window needs is skipped. Cancellation returns Cancelled.
Result<CorpusClips> loadCorpusClips(const CorpusSources& sources, const std::string& track,
                                    const FeatureSpec& features, int window,
                                    const ProgressReporter& progress);

}  // namespace segue::cli
