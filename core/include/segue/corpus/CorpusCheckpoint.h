#pragma once
// Finished blocks of a corpus run, one file each in a folder, written atomically: a run killed
// at any moment leaves whole block files or none, and the same command resumes from them. A
// file that fails its checksum, or belongs to another run (other clips or options), is reported
// and its block computed again.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "segue/corpus/CorpusBlock.h"
#include "segue/corpus/CorpusPlan.h"
#include "segue/util/Progress.h"

namespace segue {

struct CorpusCheckpointScan {
  std::vector<CorpusBlockResult> blocks;  // this run's valid blocks, by index
  int damaged = 0;                        // failed the checksum or could not be read
  int otherRun = 0;                       // written for other clips or options
  std::vector<std::string> problems;      // one line per damaged file
};

class CorpusCheckpoint {
 public:
  explicit CorpusCheckpoint(std::filesystem::path folder) : folder_(std::move(folder)) {}
  const std::filesystem::path& folder() const { return folder_; }
  std::filesystem::path fileOf(std::int64_t block) const;

  // Every block file of the folder that belongs to `plan` (none when the folder is missing).
  CorpusCheckpointScan scan(const CorpusPlan& plan) const;
  // Removes what a killed writer left: its temporary files (the blocks it finished stay).
  void removeLeftovers() const;
  // Writes a block atomically (the folder is made when missing).
  Status save(const CorpusBlockResult& result, std::uint64_t runKey) const;
  // The same for bytes already encoded (what a rank sent).
  Status saveEncoded(std::int64_t block, std::string_view bytes) const;

 private:
  std::filesystem::path folder_;
};

struct CorpusRunStats {
  std::int64_t blocks = 0;
  std::int64_t resumed = 0;   // taken from checkpoints
  std::int64_t computed = 0;  // computed by this run
  int damaged = 0;
  int otherRun = 0;
  double seconds = 0.0;  // wall time of the blocks computed here
};

// Computes every block the checkpoint lacks, here, saving each as it finishes; returns all of
// them by index. Progress says which block and the time left. Cancelled leaves the finished
// blocks saved.
Result<std::vector<CorpusBlockResult>> runCorpusBlocks(const CorpusPlan& plan,
                                                       std::span<const PoseFeatures> features,
                                                       const CorpusCheckpoint& checkpoint,
                                                       const ProgressReporter& progress,
                                                       CorpusRunStats* stats = nullptr);

// "3 min 20 s", "45 s": the time left for progress lines.
std::string durationText(double seconds);

}  // namespace segue
