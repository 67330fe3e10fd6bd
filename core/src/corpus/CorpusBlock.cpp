#include "segue/corpus/CorpusBlock.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

#include "ByteIo.h"
#include "segue/analysis/SimilarityMatrix.h"
#include "segue/util/CacheFolder.h"

namespace segue {
namespace {

constexpr char kMagic[8] = {'S', 'E', 'G', 'C', 'O', 'R', 'P', '1'};
constexpr float kNoValue = std::numeric_limits<float>::infinity();

// The overview cells one clip pair's field reaches, min-pooled tile by tile (tiles may arrive
// from several threads).
class PairOverview {
 public:
  PairOverview(const CorpusPlan& plan, int a, int b)
      : rowOffset_(plan.frameOffset(a)),
        colOffset_(plan.frameOffset(b)),
        cellFrames_(plan.overviewCellFrames()),
        cells_(plan.overviewCells()),
        firstRowCell_(rowOffset_ / cellFrames_),
        firstColCell_(colOffset_ / cellFrames_),
        rowCells_((rowOffset_ + plan.clips()[static_cast<std::size_t>(a)].frames - 1) /
                      cellFrames_ -
                  firstRowCell_ + 1),
        colCells_((colOffset_ + plan.clips()[static_cast<std::size_t>(b)].frames - 1) /
                      cellFrames_ -
                  firstColCell_ + 1),
        values_(static_cast<std::size_t>(rowCells_ * colCells_), kNoValue) {}

  void add(const SimilarityTile& tile) {
    // Pooled into cells of this tile first, then merged under the lock.
    thread_local std::vector<float> local;
    const std::int64_t r0 = (rowOffset_ + tile.rowBegin) / cellFrames_;
    const std::int64_t r1 = (rowOffset_ + tile.rowBegin + tile.rowCount - 1) / cellFrames_;
    const std::int64_t c0 = (colOffset_ + tile.colBegin) / cellFrames_;
    const std::int64_t c1 = (colOffset_ + tile.colBegin + tile.colCount - 1) / cellFrames_;
    const std::int64_t width = c1 - c0 + 1;
    local.assign(static_cast<std::size_t>((r1 - r0 + 1) * width), kNoValue);
    for (std::int64_t p = tile.rowBegin; p < tile.rowBegin + tile.rowCount; ++p) {
      float* row = local.data() + ((rowOffset_ + p) / cellFrames_ - r0) * width;
      const float* values = tile.values + (p - tile.rowBegin) * tile.colCount;
      std::int64_t q = tile.colBegin;
      const std::int64_t end = tile.colBegin + tile.colCount;
      while (q < end) {
        const std::int64_t cell = (colOffset_ + q) / cellFrames_;
        const std::int64_t runEnd = std::min(end, (cell + 1) * cellFrames_ - colOffset_);
        float low = row[cell - c0];
        for (; q < runEnd; ++q) {
          const float v = values[q - tile.colBegin];
          low = v < low ? v : low;  // NaN (undefined) never wins
        }
        row[cell - c0] = low;
      }
    }
    const std::lock_guard lock(mutex_);
    for (std::int64_t r = r0; r <= r1; ++r) {
      for (std::int64_t c = c0; c <= c1; ++c) {
        float& cell = values_[static_cast<std::size_t>((r - firstRowCell_) * colCells_ +
                                                       (c - firstColCell_))];
        cell = std::min(cell, local[static_cast<std::size_t>((r - r0) * width + (c - c0))]);
      }
    }
  }

  // Defined cells, folded onto the upper triangle.
  void appendTo(std::vector<CorpusOverviewCell>& out) const {
    for (std::int64_t i = 0; i < rowCells_; ++i) {
      for (std::int64_t j = 0; j < colCells_; ++j) {
        const float value = values_[static_cast<std::size_t>(i * colCells_ + j)];
        if (value == kNoValue) continue;
        std::int64_t r = firstRowCell_ + i;
        std::int64_t c = firstColCell_ + j;
        if (r > c) std::swap(r, c);
        out.push_back({static_cast<std::uint32_t>(r * cells_ + c), value});
      }
    }
  }

 private:
  std::int64_t rowOffset_;
  std::int64_t colOffset_;
  std::int64_t cellFrames_;
  std::int64_t cells_;
  std::int64_t firstRowCell_;
  std::int64_t firstColCell_;
  std::int64_t rowCells_;
  std::int64_t colCells_;
  std::vector<float> values_;
  std::mutex mutex_;
};

Status computePair(const CorpusPlan& plan, std::span<const PoseFeatures> features, CorpusPair pair,
                   const CancellationToken& token, CorpusPairResult& result,
                   std::vector<CorpusOverviewCell>& cells) {
  const CorpusOptions& options = plan.options();
  const PoseFeatures& a = features[static_cast<std::size_t>(pair.a)];
  const PoseFeatures& b = features[static_cast<std::size_t>(pair.b)];
  const ProgressReporter quiet({}, token);
  result.a = pair.a;
  result.b = pair.b;
  PairOverview overview(plan, pair.a, pair.b);
  const SimilarityOptions similarity{.window = options.transitions.window,
                                     .tileSize = options.transitions.tileSize};
  if (pair.a != pair.b) {
    TransitionCandidateSearch search(a.frameCount(), b.frameCount(), options.transitions);
    SEGUE_RETURN_IF_ERROR(visitSimilarityTiles(
        a, b, similarity, false,
        [&](const SimilarityTile& tile) {
          search.consume(tile);
          overview.add(tile);
        },
        quiet));
    result.candidates = search.finish();
  } else {
    SEGUE_RETURN_IF_ERROR(visitSimilarityTiles(
        a, a, similarity, true, [&](const SimilarityTile& tile) { overview.add(tile); }, quiet));
    if (options.selfLoops) {
      auto loop = detectSelfLoop(a, plan.clips()[static_cast<std::size_t>(pair.a)].fps,
                                 options.loops, quiet);
      if (loop) {
        result.loop = std::move(loop).value();
      } else if (loop.status().code() == StatusCode::NotFound ||
                 loop.status().code() == StatusCode::InvalidArgument) {
        result.loopCode = loop.status().code();
        result.loopMessage = loop.status().message();
      } else {
        return loop.status();
      }
    } else {
      result.loopCode = StatusCode::NotFound;
      result.loopMessage = "self-loops are off";
    }
  }
  if (token.isCancelled()) return Status(StatusCode::Cancelled, "corpus block cancelled");
  overview.appendTo(cells);
  return Status::ok();
}

}  // namespace

bool CorpusPairResult::operator==(const CorpusPairResult& other) const {
  const auto sameLoop = [](const std::optional<SelfLoop>& x, const std::optional<SelfLoop>& y) {
    if (x.has_value() != y.has_value()) return false;
    if (!x) return true;
    return x->from == y->from && x->to == y->to && x->cost == y->cost && x->length == y->length &&
           x->periodFrames == y->periodFrames && x->note == y->note;
  };
  return a == other.a && b == other.b && candidates == other.candidates &&
         sameLoop(loop, other.loop) && loopCode == other.loopCode &&
         loopMessage == other.loopMessage;
}

bool CorpusBlockResult::sameResult(const CorpusBlockResult& other) const {
  return block == other.block && pairs == other.pairs && cells == other.cells;
}

Result<CorpusBlockResult> computeCorpusBlock(const CorpusPlan& plan,
                                             std::span<const PoseFeatures> features,
                                             std::int64_t block, const CancellationToken& token) {
  if (block < 0 || block >= static_cast<std::int64_t>(plan.blocks().size())) {
    return Status(StatusCode::InvalidArgument,
                  "no block " + std::to_string(block) + " in the plan");
  }
  if (features.size() != plan.clips().size()) {
    return Status(StatusCode::InvalidArgument, "the features do not match the corpus clips");
  }
  const auto started = std::chrono::steady_clock::now();
  const CorpusBlock& range = plan.blocks()[static_cast<std::size_t>(block)];
  const std::int64_t count = range.endPair - range.firstPair;
  CorpusBlockResult result;
  result.block = block;
  result.pairs.resize(static_cast<std::size_t>(count));
  std::vector<std::vector<CorpusOverviewCell>> cells(static_cast<std::size_t>(count));
  std::vector<Status> status(static_cast<std::size_t>(count));
  // Many small pairs: one pair per thread (each visit then runs on its thread alone). Few: the
  // tiles of each pair share the threads.
  const bool pairsInParallel = count >= 4 * omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) if (pairsInParallel)
  for (std::int64_t k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (token.isCancelled()) {
      status[i] = Status(StatusCode::Cancelled, "corpus block cancelled");
      continue;
    }
    status[i] = computePair(plan, features, plan.pair(range.firstPair + k), token, result.pairs[i],
                            cells[i]);
  }
  for (std::int64_t k = 0; k < count; ++k) {
    const Status& s = status[static_cast<std::size_t>(k)];
    if (!s) {
      const CorpusPair pair = plan.pair(range.firstPair + k);
      return Status(s.code(), "clips '" + plan.clips()[static_cast<std::size_t>(pair.a)].name +
                                  "' and '" + plan.clips()[static_cast<std::size_t>(pair.b)].name +
                                  "': " + s.message());
    }
  }
  for (auto& pairCells : cells)
    result.cells.insert(result.cells.end(), pairCells.begin(), pairCells.end());
  std::sort(result.cells.begin(), result.cells.end(),
            [](const CorpusOverviewCell& x, const CorpusOverviewCell& y) {
              return x.index < y.index || (x.index == y.index && x.value < y.value);
            });
  // Pairs of one block may reach the same cell: keep its smallest (sorted first).
  result.cells.erase(std::unique(result.cells.begin(), result.cells.end(),
                                 [](const CorpusOverviewCell& x, const CorpusOverviewCell& y) {
                                   return x.index == y.index;
                                 }),
                     result.cells.end());
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

std::string encodeCorpusBlock(const CorpusBlockResult& result, std::uint64_t runKey) {
  detail::ByteWriter payload;
  payload.put(result.seconds);
  payload.put(static_cast<std::uint32_t>(result.pairs.size()));
  for (const CorpusPairResult& pair : result.pairs) {
    payload.put(static_cast<std::int32_t>(pair.a));
    payload.put(static_cast<std::int32_t>(pair.b));
    payload.put(static_cast<std::uint32_t>(pair.candidates.size()));
    for (const TransitionCandidate& c : pair.candidates) {
      payload.put(c.row);
      payload.put(c.col);
      payload.put(c.cost);
    }
    payload.put(static_cast<std::uint8_t>(pair.loop.has_value()));
    if (pair.loop) {
      const SelfLoop& loop = *pair.loop;
      payload.put(loop.from);
      payload.put(loop.to);
      payload.put(loop.cost);
      payload.put(loop.length);
      payload.put(loop.lengthSeconds);
      payload.put(loop.weightedCost);
      payload.put(loop.periodFrames);
      payload.putString(loop.note);
    }
    payload.put(static_cast<std::uint8_t>(pair.loopCode));
    payload.putString(pair.loopMessage);
  }
  payload.put(static_cast<std::uint32_t>(result.cells.size()));
  for (const CorpusOverviewCell& cell : result.cells) {
    payload.put(cell.index);
    payload.put(cell.value);
  }
  detail::ByteWriter file;
  file.text().append(kMagic, sizeof(kMagic));
  file.put(runKey);
  file.put(result.block);
  file.put(static_cast<std::uint64_t>(payload.text().size()));
  file.text() += payload.text();
  file.put(stableHash(file.text()));
  return std::move(file.text());
}

Result<CorpusBlockResult> decodeCorpusBlock(std::string_view bytes, const CorpusPlan& plan,
                                            const std::string& source) {
  const auto damaged = [&source](const std::string& what) {
    return Status(StatusCode::Malformed, "corpus block " + what, Location{.file = source});
  };
  constexpr std::size_t kHeader = sizeof(kMagic) + 3 * sizeof(std::uint64_t);
  if (bytes.size() < kHeader + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return damaged("file: not a Segue corpus block");
  }
  std::uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + bytes.size() - sizeof(checksum), sizeof(checksum));
  if (stableHash(bytes.substr(0, bytes.size() - sizeof(checksum))) != checksum) {
    return damaged("file: checksum mismatch (damaged or cut short)");
  }
  detail::ByteReader header(bytes.substr(sizeof(kMagic)));
  std::uint64_t key = 0;
  std::int64_t block = 0;
  std::uint64_t size = 0;
  header.get(key);
  header.get(block);
  header.get(size);
  if (key != plan.key()) {
    return Status(StatusCode::Unsupported, "corpus block of another run (other clips or options)",
                  Location{.file = source});
  }
  if (size != bytes.size() - kHeader - sizeof(checksum) || block < 0 ||
      block >= static_cast<std::int64_t>(plan.blocks().size())) {
    return damaged("file: inconsistent header");
  }
  const CorpusBlock& range = plan.blocks()[static_cast<std::size_t>(block)];
  detail::ByteReader in(bytes.substr(kHeader, size));
  CorpusBlockResult result;
  result.block = block;
  std::uint32_t pairs = 0;
  if (!in.get(result.seconds) || !in.get(pairs) ||
      pairs != static_cast<std::uint64_t>(range.endPair - range.firstPair)) {
    return damaged("file: wrong pair count");
  }
  for (std::uint32_t k = 0; k < pairs; ++k) {
    CorpusPairResult pair;
    std::int32_t a = 0;
    std::int32_t b = 0;
    std::uint32_t candidates = 0;
    if (!in.get(a) || !in.get(b) || !in.get(candidates) ||
        candidates > in.remaining() / (2 * sizeof(std::int64_t) + sizeof(float))) {
      return damaged("file: pair " + std::to_string(k) + " cut short");
    }
    const CorpusPair expected = plan.pair(range.firstPair + k);
    if (a != expected.a || b != expected.b) return damaged("file: pairs out of order");
    pair.a = a;
    pair.b = b;
    pair.candidates.resize(candidates);
    for (TransitionCandidate& c : pair.candidates) {
      in.get(c.row);
      in.get(c.col);
      in.get(c.cost);
    }
    std::uint8_t hasLoop = 0;
    if (!in.get(hasLoop)) return damaged("file: pair " + std::to_string(k) + " cut short");
    if (hasLoop != 0) {
      SelfLoop loop;
      if (!in.get(loop.from) || !in.get(loop.to) || !in.get(loop.cost) || !in.get(loop.length) ||
          !in.get(loop.lengthSeconds) || !in.get(loop.weightedCost) || !in.get(loop.periodFrames) ||
          !in.getString(loop.note)) {
        return damaged("file: self-loop of pair " + std::to_string(k) + " cut short");
      }
      loop.parameters = plan.options().loops;
      pair.loop = std::move(loop);
    }
    std::uint8_t code = 0;
    if (!in.get(code) || code > static_cast<std::uint8_t>(StatusCode::Internal) ||
        !in.getString(pair.loopMessage)) {
      return damaged("file: pair " + std::to_string(k) + " cut short");
    }
    pair.loopCode = static_cast<StatusCode>(code);
    result.pairs.push_back(std::move(pair));
  }
  std::uint32_t cells = 0;
  if (!in.get(cells) || cells > in.remaining() / (sizeof(std::uint32_t) + sizeof(float))) {
    return damaged("file: overview cells cut short");
  }
  result.cells.resize(cells);
  const auto cellCount = static_cast<std::uint64_t>(plan.overviewCells() * plan.overviewCells());
  for (CorpusOverviewCell& cell : result.cells) {
    in.get(cell.index);
    in.get(cell.value);
    if (cell.index >= cellCount) return damaged("file: overview cell out of range");
  }
  if (in.remaining() != 0) return damaged("file: bytes after the overview");
  return result;
}

}  // namespace segue
