#pragma once
// A corpus: many clips whose all-pairs DistMotion field is cut into blocks of whole clip pairs.
// A block holds everything its pairs need (no tile of a pair's field lies in another block), so
// blocks can be computed in any order, on any machine, checkpointed one by one, and put together
// into the same result however and wherever they were computed.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/TransitionEdges.h"
#include "segue/util/Status.h"

namespace segue {

struct CorpusClip {
  std::string name;  // unique within the corpus
  std::int64_t frames = 0;
  double fps = 30.0;
};

inline constexpr int kDefaultCorpusEdgesPerPair = 16;

struct CorpusOptions {
  FeatureSpec features;
  // Every local minimum below the threshold is kept per clip pair (the mode is ignored), at most
  // maxEdgesPerPair of them (0: all): the candidates a graph is then chosen from.
  TransitionOptions transitions{.maxEdgesPerPair = kDefaultCorpusEdgesPerPair};
  bool selfLoops = true;
  SelfLoopOptions loops;  // its window is taken from `transitions`
  // The overview picture: at most this many cells a side, each the minimum of its frame pairs.
  std::int64_t overviewCells = 1024;
  // Frame pairs per block: about a quarter of a second of both cores here, so a kill loses
  // little and ranks of a cluster share the work evenly.
  double blockPairs = 2.5e8;
  Status validate() const;
  // What changes a block's result, as text: part of the run key.
  std::string describe() const;
};

// Clip pair k of the enumeration (a, b), a <= b, in row order: (0,0), (0,1) .. (0,C-1), (1,1) ..
struct CorpusPair {
  int a = 0;
  int b = 0;
};

struct CorpusBlock {
  std::int64_t index = 0;
  std::int64_t firstPair = 0;  // [firstPair, endPair) of the enumeration
  std::int64_t endPair = 0;
  double framePairs = 0.0;  // what it costs: frame pairs of its fields
};

class CorpusPlan {
 public:
  // `contentKey` stands for the clips' data (corpusContentKey of their features): a checkpoint
  // of other data or other options is not this run's.
  static Result<CorpusPlan> make(std::vector<CorpusClip> clips, const CorpusOptions& options,
                                 std::uint64_t contentKey);

  const std::vector<CorpusClip>& clips() const { return clips_; }
  const std::vector<CorpusBlock>& blocks() const { return blocks_; }
  const CorpusOptions& options() const { return options_; }
  std::uint64_t key() const { return key_; }
  std::int64_t pairCount() const { return pairStart_.back(); }
  CorpusPair pair(std::int64_t k) const;
  std::int64_t frameOffset(int clip) const { return offsets_[static_cast<std::size_t>(clip)]; }
  std::int64_t totalFrames() const { return offsets_.back(); }
  double totalFramePairs() const { return totalFramePairs_; }
  // The overview: cells x cells, cellFrames x cellFrames frames each.
  std::int64_t overviewCells() const { return cells_; }
  std::int64_t overviewCellFrames() const { return cellFrames_; }

 private:
  std::vector<CorpusClip> clips_;
  CorpusOptions options_;
  std::uint64_t key_ = 0;
  std::vector<std::int64_t> offsets_;    // first corpus frame of each clip, then the total
  std::vector<std::int64_t> pairStart_;  // first pair index of each row a, then the count
  std::vector<CorpusBlock> blocks_;
  double totalFramePairs_ = 0.0;
  std::int64_t cells_ = 0;
  std::int64_t cellFrames_ = 1;
};

// What a pair's field costs to compute (the self pair: its upper triangle).
double corpusPairCost(const CorpusClip& a, const CorpusClip& b, bool self);

// A stable hash of the clips' feature data and validity, in order.
std::uint64_t corpusContentKey(std::span<const PoseFeatures> features);

}  // namespace segue
