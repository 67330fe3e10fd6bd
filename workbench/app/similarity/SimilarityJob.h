#pragma once
// The similarity of two clips as the similarity view shows it: DistMotion of every frame pair
// (min-pooled when too large to show whole), the self-loop of a clip with itself, and the
// transition candidates between two different clips. Plain data, computed on a worker.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/TransitionEdges.h"
#include "segue/capture/Capture.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue::app {

struct SimilarityRequest {
  TrackRole role = TrackRole::Sensor;  // the track compared (the sensor's when absent)
  int window = parameter_defaults::kSimilarityWindow;
  FeatureSpec features;  // DistPose's feature points
  double transitionThreshold = kDefaultTransitionThreshold;
  double selfLoopThreshold = parameter_defaults::kSelfLoopThreshold;
  double minLoopSeconds = parameter_defaults::kSelfLoopMinSeconds;
  SelfLoopRule selfLoopRule = SelfLoopRule::Repetition;
  double maxPeriodSeconds = parameter_defaults::kSelfLoopMaxPeriodSeconds;  // repetition rule
  std::int64_t maxDisplayCells = 2048;  // larger matrices are min-pooled to this
  int maxTransitionMarks = 40;
  // Tracks computed outside the captures (the re-estimated ones): used instead of the role's.
  std::shared_ptr<const SkeletonTrack> trackA;
  std::shared_ptr<const SkeletonTrack> trackB;
};

struct SimilarityResult {
  Status status;               // not Ok: nothing else is set
  std::int64_t frameRows = 0;  // frames of clip A
  std::int64_t frameCols = 0;  // frames of clip B
  int window = 0;              // DistMotion's N
  double fps = 0.0;            // clip A's rate
  // Display grid: rows x cols cells of blockRows x blockCols frames (1 x 1: the full matrix).
  std::vector<float> values;
  std::int64_t rows = 0;
  std::int64_t cols = 0;
  std::int64_t blockRows = 1;
  std::int64_t blockCols = 1;
  std::optional<SelfLoop> selfLoop;              // same clip only
  Status selfLoopStatus;                         // why there is none (NotFound: no pair qualifies)
  std::vector<TransitionCandidate> transitions;  // different clips only, cheapest first
  TrackRole roleUsed = TrackRole::Sensor;
};

// `same`: a and b are one clip (self-similarity).
SimilarityResult computeSimilarity(const Capture& a, const Capture& b, bool same,
                                   const SimilarityRequest& request,
                                   const ProgressReporter& progress = {});

// The track a similarity of `capture` uses for `role`: that role's, else the sensor's, else
// the first.
const SkeletonTrack* similarityTrack(const Capture& capture, TrackRole role);

}  // namespace segue::app
