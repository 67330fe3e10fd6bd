#pragma once
// Motion search across a corpus: the windows of the corpus that best match a query motion, by
// DistMotion (the motion-graph paper eq. 3) with the query's own length as the window. The
// index `segue corpus` writes keeps every clip's pose features (the feature points, 12 bytes per
// point and frame, and which frames are valid) and nothing else: no captures, no depth, no
// skeletons, so a query needs no clip to be read again.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

struct MotionSearchIndex {
  std::vector<PoseFeatures> clips;  // named as the corpus names them
  std::vector<double> fps;          // by clip
  FeatureSpec spec;
  std::int64_t frames() const;
};

inline constexpr const char* kMotionSearchIndexFile = "search-index.bin";

// Written atomically, with a checksum; `fps` by clip.
Status writeMotionSearchIndex(const std::filesystem::path& file,
                              std::span<const PoseFeatures> clips, std::span<const double> fps);
// Checks magic, sizes and checksum; a damaged index is an error naming the file.
Result<MotionSearchIndex> readMotionSearchIndex(const std::filesystem::path& file);

struct MotionMatch {
  int clip = 0;
  std::int64_t firstFrame = 0;  // the matching window, inclusive, in the clip's frames
  std::int64_t lastFrame = 0;
  float cost = 0.0F;  // DistMotion of the query's middle against the window's middle
  bool operator==(const MotionMatch&) const = default;
};

struct MotionSearchOptions {
  int count = 10;  // k best windows
  // Two matches in one clip lie at least this share of the query's length apart (otherwise the
  // k best would be one valley, a frame apart each).
  double separation = 0.5;
  int tileSize = 1024;
  Status validate() const;
};

// The query must have an even number of frames, 2N: its window is N, and a match is a corpus
// window of 2N frames whose DistMotion against it is among the k lowest (ties by clip, then
// frame). Cancellation returns Cancelled.
Result<std::vector<MotionMatch>> searchMotion(const MotionSearchIndex& index,
                                              const PoseFeatures& query,
                                              const MotionSearchOptions& options,
                                              const ProgressReporter& progress = {});

// Frames [first, first + count) of `clip` as features of their own.
Result<PoseFeatures> sliceFeatures(const PoseFeatures& clip, std::int64_t first,
                                   std::int64_t count);

}  // namespace segue
