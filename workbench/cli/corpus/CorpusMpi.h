#pragma once
// `segue corpus` under mpirun: the blocks of a corpus shared among ranks. Rank 0 hands out
// blocks one at a time as ranks ask (blocks differ in cost, so none waits on a fixed share),
// computes blocks itself meanwhile, checks and checkpoints what comes back, and puts the result
// together; the other ranks only compute. Every rank reads the same clips: a rank whose clips or
// options differ (another run key) stops the run with a message. Built with SEGUE_WITH_MPI.

#include <span>
#include <vector>

#include "segue/corpus/CorpusCheckpoint.h"

namespace segue::cli {

class MpiRanks {
 public:
  MpiRanks() = default;
  ~MpiRanks();
  MpiRanks(const MpiRanks&) = delete;
  MpiRanks& operator=(const MpiRanks&) = delete;

  // Joins the MPI job when an MPI launcher started this process; otherwise stays alone (rank 0
  // of 1) and never touches MPI.
  Status join();
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool joined_ = false;
  int rank_ = 0;
  int size_ = 1;
};

// Rank 0 returns every block by index; the other ranks return an empty list once no block is
// left. `stats` (rank 0) counts blocks computed on any rank as computed.
Result<std::vector<CorpusBlockResult>> runCorpusBlocksOnRanks(
    const MpiRanks& ranks, const CorpusPlan& plan, std::span<const PoseFeatures> features,
    const CorpusCheckpoint& checkpoint, const ProgressReporter& progress, CorpusRunStats* stats);

}  // namespace segue::cli
