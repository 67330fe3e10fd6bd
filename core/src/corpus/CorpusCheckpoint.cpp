#include "segue/corpus/CorpusCheckpoint.h"

#include <chrono>
#include <cmath>
#include <optional>

#include "ByteIo.h"
#include "segue/util/AtomicFile.h"

namespace segue {

std::string durationText(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const auto total = static_cast<long long>(std::llround(seconds));
  if (total < 60) return std::to_string(total) + " s";
  if (total < 3600) return std::to_string(total / 60) + " min " + std::to_string(total % 60) + " s";
  return std::to_string(total / 3600) + " h " + std::to_string((total % 3600) / 60) + " min";
}

std::filesystem::path CorpusCheckpoint::fileOf(std::int64_t block) const {
  return folder_ / ("block-" + std::to_string(block) + ".bin");
}

CorpusCheckpointScan CorpusCheckpoint::scan(const CorpusPlan& plan) const {
  CorpusCheckpointScan scan;
  std::error_code error;
  if (!std::filesystem::is_directory(folder_, error)) return scan;
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(plan.blocks().size()); ++b) {
    const std::filesystem::path file = fileOf(b);
    if (!std::filesystem::exists(file, error)) continue;
    auto bytes = detail::readFileBytes(file, "the corpus block");
    Result<CorpusBlockResult> block = bytes ? decodeCorpusBlock(*bytes, plan, file.string())
                                            : Result<CorpusBlockResult>(bytes.status());
    if (block && block->block == b) {
      scan.blocks.push_back(std::move(block).value());
    } else if (!block && block.status().code() == StatusCode::Unsupported) {
      ++scan.otherRun;
    } else {
      ++scan.damaged;
      scan.problems.push_back(block ? file.string() + ": holds another block"
                                    : block.status().describe());
    }
  }
  return scan;
}

void CorpusCheckpoint::removeLeftovers() const {
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder_, error);
       !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(".block-", 0) == 0 && name.find(".tmp-") != std::string::npos) {
      std::error_code ignored;
      std::filesystem::remove(it->path(), ignored);
    }
  }
}

Status CorpusCheckpoint::saveEncoded(std::int64_t block, std::string_view bytes) const {
  std::error_code error;
  std::filesystem::create_directories(folder_, error);
  if (error) {
    return Status(StatusCode::IoError, "cannot make the checkpoint folder: " + error.message(),
                  Location{.file = folder_.string()});
  }
  return writeFileAtomically(fileOf(block), bytes);
}

Status CorpusCheckpoint::save(const CorpusBlockResult& result, std::uint64_t runKey) const {
  return saveEncoded(result.block, encodeCorpusBlock(result, runKey));
}

Result<std::vector<CorpusBlockResult>> runCorpusBlocks(const CorpusPlan& plan,
                                                       std::span<const PoseFeatures> features,
                                                       const CorpusCheckpoint& checkpoint,
                                                       const ProgressReporter& progress,
                                                       CorpusRunStats* stats) {
  CorpusRunStats local;
  CorpusRunStats& s = stats != nullptr ? *stats : local;
  const auto blockCount = static_cast<std::int64_t>(plan.blocks().size());
  s.blocks = blockCount;
  checkpoint.removeLeftovers();
  CorpusCheckpointScan scan = checkpoint.scan(plan);
  s.damaged = scan.damaged;
  s.otherRun = scan.otherRun;
  s.resumed = static_cast<std::int64_t>(scan.blocks.size());

  std::vector<std::optional<CorpusBlockResult>> byIndex(static_cast<std::size_t>(blockCount));
  double remainingCost = 0.0;
  for (CorpusBlockResult& block : scan.blocks) {
    const auto index = static_cast<std::size_t>(block.block);
    byIndex[index] = std::move(block);
  }
  for (std::int64_t b = 0; b < blockCount; ++b) {
    if (!byIndex[static_cast<std::size_t>(b)]) {
      remainingCost += plan.blocks()[static_cast<std::size_t>(b)].framePairs;
    }
  }
  const double totalCost = plan.totalFramePairs();
  double doneCost = totalCost - remainingCost;
  double computedCost = 0.0;
  const auto started = std::chrono::steady_clock::now();
  for (std::int64_t b = 0; b < blockCount; ++b) {
    auto& slot = byIndex[static_cast<std::size_t>(b)];
    if (slot) continue;
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "corpus run stopped");
    auto block = computeCorpusBlock(plan, features, b, progress.token());
    if (!block) return block.status();
    SEGUE_RETURN_IF_ERROR(checkpoint.save(*block, plan.key()));
    const double cost = plan.blocks()[static_cast<std::size_t>(b)].framePairs;
    doneCost += cost;
    computedCost += cost;
    ++s.computed;
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double left = s.seconds / computedCost * (totalCost - doneCost);
    progress.report(doneCost / totalCost, "block " + std::to_string(b + 1) + " of " +
                                              std::to_string(blockCount) + ", about " +
                                              durationText(left) + " left");
    slot = std::move(block).value();
  }
  std::vector<CorpusBlockResult> all;
  all.reserve(byIndex.size());
  for (auto& block : byIndex)
    all.push_back(std::move(*block));
  return all;
}

}  // namespace segue
