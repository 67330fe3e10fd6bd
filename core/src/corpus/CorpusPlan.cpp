#include "segue/corpus/CorpusPlan.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "segue/util/CacheFolder.h"
#include "segue/util/NumberText.h"

namespace segue {

Status CorpusOptions::validate() const {
  SEGUE_RETURN_IF_ERROR(transitions.validate());
  if (selfLoops) {
    SelfLoopOptions withWindow = loops;
    withWindow.window = transitions.window;
    SEGUE_RETURN_IF_ERROR(withWindow.validate());
  }
  if (overviewCells < 16 || overviewCells > 8192) {
    return Status(StatusCode::InvalidArgument,
                  "overview cells must be in 16 .. 8192, got " + std::to_string(overviewCells));
  }
  if (!(blockPairs >= 1e3 && blockPairs <= 1e12)) {
    return Status(StatusCode::InvalidArgument,
                  "frame pairs per block must be in 1e3 .. 1e12, got " + shortestText(blockPairs));
  }
  return Status::ok();
}

std::string CorpusOptions::describe() const {
  const TransitionOptions& t = transitions;
  std::string text = "features=" + features.describe() + ";window=" + std::to_string(t.window) +
                     ";threshold=" + shortestText(t.threshold) +
                     ";radius=" + std::to_string(t.neighbourhoodRadius) +
                     ";per_pair=" + std::to_string(t.maxEdgesPerPair) +
                     ";overview=" + std::to_string(overviewCells) +
                     ";block_pairs=" + shortestText(blockPairs) +
                     ";loops=" + (selfLoops ? "1" : "0");
  if (selfLoops) {
    text += ";loop_rule=" + std::string(toString(loops.rule)) +
            ";loop_threshold=" + shortestText(loops.threshold) +
            ";min_loop=" + shortestText(loops.minLoopSeconds) +
            ";max_period=" + shortestText(loops.maxPeriodSeconds) +
            ";tolerance=" + shortestText(loops.periodTolerance) +
            ";strong=" + shortestText(loops.strongMinimum) +
            ";depth=" + shortestText(loops.minRepetitionDepth) +
            ";submultiple=" + shortestText(loops.submultipleMargin) +
            ";pause=" + shortestText(loops.pauseSpeedFraction) +
            ";moving=" + shortestText(loops.minMovingFraction);
  }
  return text;
}

double corpusPairCost(const CorpusClip& a, const CorpusClip& b, bool self) {
  const double pairs = static_cast<double>(a.frames) * static_cast<double>(b.frames);
  return self ? 0.5 * pairs : pairs;
}

std::uint64_t corpusContentKey(std::span<const PoseFeatures> features) {
  std::uint64_t hash = kStableHashStart;
  for (const PoseFeatures& clip : features) {
    const std::int64_t frames = clip.frameCount();
    hash =
        stableHash(std::string_view(reinterpret_cast<const char*>(&frames), sizeof(frames)), hash);
    for (int f = 0; f < clip.featureCount(); ++f) {
      for (int axis = 0; axis < 3; ++axis) {
        hash = stableHash(std::string_view(reinterpret_cast<const char*>(clip.coordinate(f, axis)),
                                           static_cast<std::size_t>(frames) * sizeof(float)),
                          hash);
      }
    }
    std::string valid(static_cast<std::size_t>(frames), '\0');
    for (std::int64_t t = 0; t < frames; ++t)
      valid[static_cast<std::size_t>(t)] = clip.frameValid(t) ? '1' : '0';
    hash = stableHash(valid, hash);
  }
  return hash;
}

Result<CorpusPlan> CorpusPlan::make(std::vector<CorpusClip> clips, const CorpusOptions& options,
                                    std::uint64_t contentKey) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (clips.empty()) return Status(StatusCode::InvalidArgument, "a corpus needs at least one clip");
  CorpusPlan plan;
  plan.options_ = options;
  plan.options_.loops.window = options.transitions.window;
  plan.options_.transitions.mode = TransitionMode::AllLocalMinima;
  plan.clips_ = std::move(clips);
  const auto count = static_cast<std::int64_t>(plan.clips_.size());

  plan.offsets_.assign(1, 0);
  for (const CorpusClip& clip : plan.clips_) {
    if (clip.frames <= 0) {
      return Status(StatusCode::InvalidArgument, "corpus clip '" + clip.name + "' has no frames");
    }
    plan.offsets_.push_back(plan.offsets_.back() + clip.frames);
  }
  plan.pairStart_.assign(1, 0);
  for (std::int64_t a = 0; a < count; ++a)
    plan.pairStart_.push_back(plan.pairStart_.back() + (count - a));

  // Blocks: runs of consecutive pairs until the cost reaches blockPairs (a large pair is a block
  // of its own).
  CorpusBlock current;
  for (std::int64_t k = 0; k < plan.pairCount(); ++k) {
    const CorpusPair pair = plan.pair(k);
    const double cost =
        corpusPairCost(plan.clips_[static_cast<std::size_t>(pair.a)],
                       plan.clips_[static_cast<std::size_t>(pair.b)], pair.a == pair.b);
    current.endPair = k + 1;
    current.framePairs += cost;
    plan.totalFramePairs_ += cost;
    if (current.framePairs >= options.blockPairs) {
      plan.blocks_.push_back(current);
      current = CorpusBlock{.index = static_cast<std::int64_t>(plan.blocks_.size()),
                            .firstPair = k + 1,
                            .endPair = k + 1};
    }
  }
  if (current.endPair > current.firstPair) plan.blocks_.push_back(current);

  plan.cells_ = std::min<std::int64_t>(options.overviewCells, plan.totalFrames());
  plan.cellFrames_ = (plan.totalFrames() + plan.cells_ - 1) / plan.cells_;
  plan.cells_ = (plan.totalFrames() + plan.cellFrames_ - 1) / plan.cellFrames_;

  std::string keyText = plan.options_.describe();
  for (const CorpusClip& clip : plan.clips_) {
    keyText += "|" + clip.name + ":" + std::to_string(clip.frames) + "@" + shortestText(clip.fps);
  }
  plan.key_ = stableHash(keyText, contentKey);
  return plan;
}

CorpusPair CorpusPlan::pair(std::int64_t k) const {
  // The row a whose pairs hold k: the last start at or before it.
  const auto row =
      std::upper_bound(pairStart_.begin(), pairStart_.end(), k) - pairStart_.begin() - 1;
  const std::int64_t a = row;
  const std::int64_t b = a + (k - pairStart_[static_cast<std::size_t>(row)]);
  return {static_cast<int>(a), static_cast<int>(b)};
}

}  // namespace segue
