#pragma once
// One block of a corpus computed: for each clip pair its transition candidates (or, for a clip
// with itself, its self-loop), and the overview cells its fields reach. Encoded as bytes with a
// checksum, which is what a checkpoint file holds and what an MPI rank sends.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/TransitionEdges.h"
#include "segue/corpus/CorpusPlan.h"
#include "segue/util/Progress.h"

namespace segue {

struct CorpusPairResult {
  int a = 0;
  int b = 0;
  // a != b: rows are frames of a, columns frames of b; sorted by beats().
  std::vector<TransitionCandidate> candidates;
  // a == b: the clip's self-loop, or why it has none.
  std::optional<SelfLoop> loop;
  StatusCode loopCode = StatusCode::Ok;
  std::string loopMessage;
  bool operator==(const CorpusPairResult& other) const;
};

// A cell of the overview's upper triangle (row <= column), row-major index over cells x cells.
struct CorpusOverviewCell {
  std::uint32_t index = 0;
  float value = 0.0F;  // the smallest defined DistMotion of its frame pairs
  bool operator==(const CorpusOverviewCell&) const = default;
};

struct CorpusBlockResult {
  std::int64_t block = 0;
  std::vector<CorpusPairResult> pairs;    // in enumeration order
  std::vector<CorpusOverviewCell> cells;  // by index
  double seconds = 0.0;                   // what computing it took (not part of the result proper)
  // The result proper: everything but the time taken.
  bool sameResult(const CorpusBlockResult& other) const;
};

// Computes block `block` of the plan from the clips' features (in plan order). Pairs run in
// parallel when there are enough of them, else each pair's tiles do. Returns Cancelled when the
// token is set.
Result<CorpusBlockResult> computeCorpusBlock(const CorpusPlan& plan,
                                             std::span<const PoseFeatures> features,
                                             std::int64_t block, const CancellationToken& token);

// Bytes of a block result under a run key: a header (magic, key, block, size), the payload and
// a checksum over both. Plain little-endian numbers: ranks must share the byte order.
std::string encodeCorpusBlock(const CorpusBlockResult& result, std::uint64_t runKey);
// Checks magic, key, sizes and checksum; a self-loop's parameters are taken from `plan`.
// `source` names the bytes in messages (a file, a rank).
Result<CorpusBlockResult> decodeCorpusBlock(std::string_view bytes, const CorpusPlan& plan,
                                            const std::string& source);

}  // namespace segue
