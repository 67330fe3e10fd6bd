#include "CorpusMpi.h"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace segue::cli {
namespace {

enum Tag : int {
  kRequest = 1,  // worker -> root: the worker's run key; it wants a block
  kAssign = 2,   // root -> worker: a block index, or -1 when none is left
  kResult = 3,   // worker -> root: an encoded block; it wants another
  kFailure = 4,  // worker -> root: why a block could not be computed
};

constexpr std::int64_t kNoBlock = -1;

bool startedByMpiLauncher() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(variable) != nullptr) return true;
  }
  return false;
}

// Blocking MPI calls spin on a core; rank 0 needs its cores for blocks, so it polls gently.
MPI_Status waitForMessage() {
  MPI_Status status;
  int arrived = 0;
  while (true) {
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (arrived != 0) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void assign(int rank, std::int64_t block) {
  MPI_Send(&block, 1, MPI_INT64_T, rank, kAssign, MPI_COMM_WORLD);
}

std::string receiveBytes(const MPI_Status& status) {
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  MPI_Recv(bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

Result<std::vector<CorpusBlockResult>> runWorker(const CorpusPlan& plan,
                                                 std::span<const PoseFeatures> features,
                                                 const ProgressReporter& progress) {
  std::uint64_t key = plan.key();
  MPI_Send(&key, 1, MPI_UINT64_T, 0, kRequest, MPI_COMM_WORLD);
  while (true) {
    std::int64_t block = kNoBlock;
    MPI_Recv(&block, 1, MPI_INT64_T, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (block == kNoBlock) return std::vector<CorpusBlockResult>{};
    auto computed = computeCorpusBlock(plan, features, block, progress.token());
    if (!computed) {
      const std::string message = computed.status().describe();
      MPI_Send(message.data(), static_cast<int>(message.size()), MPI_BYTE, 0, kFailure,
               MPI_COMM_WORLD);
      continue;  // rank 0 answers with kNoBlock
    }
    const std::string bytes = encodeCorpusBlock(*computed, plan.key());
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD);
  }
}

// What rank 0 and its own computing thread share.
struct Ledger {
  std::mutex mutex;
  std::deque<std::int64_t> pending;
  std::vector<std::optional<CorpusBlockResult>> done;
  std::optional<Status> failure;
  double doneCost = 0.0;
  std::int64_t computed = 0;

  std::optional<std::int64_t> next() {
    const std::lock_guard lock(mutex);
    if (failure || pending.empty()) return std::nullopt;
    const std::int64_t block = pending.front();
    pending.pop_front();
    return block;
  }
  void fail(Status status) {
    const std::lock_guard lock(mutex);
    if (!failure) failure = std::move(status);
  }
};

Result<std::vector<CorpusBlockResult>> runRoot(const MpiRanks& ranks, const CorpusPlan& plan,
                                               std::span<const PoseFeatures> features,
                                               const CorpusCheckpoint& checkpoint,
                                               const ProgressReporter& progress,
                                               CorpusRunStats& stats) {
  const auto blockCount = static_cast<std::int64_t>(plan.blocks().size());
  Ledger ledger;
  ledger.done.resize(static_cast<std::size_t>(blockCount));
  checkpoint.removeLeftovers();
  CorpusCheckpointScan scan = checkpoint.scan(plan);
  stats.blocks = blockCount;
  stats.resumed = static_cast<std::int64_t>(scan.blocks.size());
  stats.damaged = scan.damaged;
  stats.otherRun = scan.otherRun;
  for (CorpusBlockResult& block : scan.blocks) {
    ledger.doneCost += plan.blocks()[static_cast<std::size_t>(block.block)].framePairs;
    ledger.done[static_cast<std::size_t>(block.block)] = std::move(block);
  }
  for (std::int64_t b = 0; b < blockCount; ++b) {
    if (!ledger.done[static_cast<std::size_t>(b)]) ledger.pending.push_back(b);
  }
  const double total = plan.totalFramePairs();
  const double startCost = ledger.doneCost;
  const auto started = std::chrono::steady_clock::now();
  // Called with the ledger locked.
  const auto record = [&](CorpusBlockResult block, int rank) {
    ledger.doneCost += plan.blocks()[static_cast<std::size_t>(block.block)].framePairs;
    ++ledger.computed;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double left = seconds / (ledger.doneCost - startCost) * (total - ledger.doneCost);
    progress.report(ledger.doneCost / total,
                    "block " + std::to_string(block.block + 1) + " of " +
                        std::to_string(blockCount) + " (rank " + std::to_string(rank) + " of " +
                        std::to_string(ranks.size()) + "), about " + durationText(left) + " left");
    ledger.done[static_cast<std::size_t>(block.block)] = std::move(block);
  };

  // Rank 0 computes too, on a thread of its own (only this thread calls MPI).
  std::thread local([&] {
    while (const auto block = ledger.next()) {
      if (progress.cancelled()) {
        ledger.fail(Status(StatusCode::Cancelled, "corpus run stopped"));
        return;
      }
      auto computed = computeCorpusBlock(plan, features, *block, progress.token());
      if (!computed) {
        ledger.fail(computed.status());
        return;
      }
      if (Status saved = checkpoint.save(*computed, plan.key()); !saved) {
        ledger.fail(saved);
        return;
      }
      const std::lock_guard lock(ledger.mutex);
      record(std::move(computed).value(), 0);
    }
  });

  int working = ranks.size() - 1;
  while (working > 0) {
    const MPI_Status message = waitForMessage();
    const int rank = message.MPI_SOURCE;
    if (message.MPI_TAG == kRequest) {
      std::uint64_t key = 0;
      MPI_Recv(&key, 1, MPI_UINT64_T, rank, kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (key != plan.key()) {
        ledger.fail(Status(StatusCode::InvalidArgument,
                           "rank " + std::to_string(rank) +
                               " read other clips or options than rank 0: every rank must see "
                               "the same files"));
      }
    } else if (message.MPI_TAG == kResult) {
      const std::string bytes = receiveBytes(message);
      auto block = decodeCorpusBlock(bytes, plan, "rank " + std::to_string(rank));
      Status saved = block ? checkpoint.saveEncoded(block->block, bytes) : block.status();
      if (!saved) {
        ledger.fail(saved);
      } else {
        const std::lock_guard lock(ledger.mutex);
        record(std::move(block).value(), rank);
      }
    } else if (message.MPI_TAG == kFailure) {
      const std::string text = receiveBytes(message);
      ledger.fail(Status(progress.cancelled() ? StatusCode::Cancelled : StatusCode::Internal,
                         "rank " + std::to_string(rank) + ": " + text));
    }
    if (progress.cancelled()) ledger.fail(Status(StatusCode::Cancelled, "corpus run stopped"));
    const auto next = ledger.next();
    assign(rank, next ? *next : kNoBlock);
    if (!next) --working;
  }
  local.join();
  stats.computed = ledger.computed;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (ledger.failure) return *ledger.failure;
  std::vector<CorpusBlockResult> all;
  all.reserve(ledger.done.size());
  for (auto& block : ledger.done)
    all.push_back(std::move(*block));
  return all;
}

}  // namespace

MpiRanks::~MpiRanks() {
  if (joined_) MPI_Finalize();
}

Status MpiRanks::join() {
  if (joined_ || !startedByMpiLauncher()) return Status::ok();
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    return Status(StatusCode::Internal, "MPI could not be started");
  }
  joined_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_FUNNELED) {
    return Status(StatusCode::Unsupported, "this MPI library offers no threads beside MPI calls");
  }
  return Status::ok();
}

Result<std::vector<CorpusBlockResult>> runCorpusBlocksOnRanks(
    const MpiRanks& ranks, const CorpusPlan& plan, std::span<const PoseFeatures> features,
    const CorpusCheckpoint& checkpoint, const ProgressReporter& progress, CorpusRunStats* stats) {
  CorpusRunStats local;
  if (ranks.rank() != 0) return runWorker(plan, features, progress);
  return runRoot(ranks, plan, features, checkpoint, progress, stats != nullptr ? *stats : local);
}

}  // namespace segue::cli
