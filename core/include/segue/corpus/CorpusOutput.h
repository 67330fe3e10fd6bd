#pragma once
// A `segue corpus` output folder read back for display: each clip with its self-loop and how
// much of it lies in the graph's largest strongly connected component, the run's totals, and
// the min-pooled overview. Errors name the file and what is wrong; nothing is half-read.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "segue/util/Status.h"

namespace segue {

inline constexpr const char* kCorpusFormatName = "segue.corpus";
inline constexpr int kCorpusFormatVersion = 1;

struct CorpusOutputClip {
  std::string name;
  std::string file;
  std::int64_t frames = 0;
  double fps = 30.0;
  std::int64_t firstCorpusFrame = 0;
  struct Loop {
    std::int64_t from = 0;
    std::int64_t to = 0;
    double lengthSeconds = 0.0;
    double cost = 0.0;
  };
  std::optional<Loop> loop;
  std::string noLoopReason;
  std::int64_t sccFrames = 0;  // its frames in the largest strongly connected component
};

struct CorpusOutput {
  std::filesystem::path folder;
  std::vector<CorpusOutputClip> clips;
  std::int64_t skipped = 0;
  std::int64_t frames = 0;
  std::int64_t candidates = 0;
  std::int64_t sccFrames = 0;
  int sccClips = 0;
  double threshold = 0.0;
  int window = 0;
  std::int64_t overviewCells = 0;
  std::int64_t overviewCellFrames = 1;
  std::vector<float> overview;  // cells x cells
};

// Reads corpus.json and overview.npy of `folder`.
Result<CorpusOutput> readCorpusOutput(const std::filesystem::path& folder);

}  // namespace segue
