#pragma once
// Transition edges between clips (the motion-graph paper §3.2): frame pairs (p in A, q in B) whose
// motion windows match, i.e. DistMotion(p, q) below a threshold. Either the single best pair of a
// clip pair (the paper) or every local minimum of the DistMotion field below the threshold (Kovar
// et al. 2002). The field is streamed tile by tile, so memory stays bounded for long clips.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SimilarityMatrix.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

enum class TransitionMode : std::uint8_t {
  BestPair,        // the paper: the one pair with the smallest DistMotion below the threshold
  AllLocalMinima,  // Kovar et al.: every local minimum of the field below the threshold
};
const char* toString(TransitionMode mode);

// 0.5 m of DistMotion over the default five feature points is a mean mismatch of 10 cm per
// point across the window, the self-loop default too (one threshold scale for the graph). On
// the MSRC-12 recordings it admits most matches one repetition apart (medians 0.19 and 0.35)
// and refuses the closest pair between a lift-arms and a kick (0.56): docs/motion-graph.md.
inline constexpr double kDefaultTransitionThreshold = parameter_defaults::kTransitionThreshold;

struct TransitionOptions {
  double threshold = kDefaultTransitionThreshold;      // metres of DistMotion; pairs must lie below
  int window = parameter_defaults::kSimilarityWindow;  // N of eq. 3
  TransitionMode mode = TransitionMode::BestPair;
  // AllLocalMinima: a pair is a minimum when no pair within this Chebyshev distance (a
  // (2r+1) x (2r+1) neighbourhood) beats it. Larger radii give fewer, better separated edges.
  int neighbourhoodRadius = 1;
  int maxEdgesPerPair = 0;  // keep only the cheapest per ordered clip pair; 0 keeps all
  int tileSize = 1024;      // edge of the streamed tiles (memory: threads x tileSize^2 floats)
  Status validate() const;
};

// One matching frame pair of a DistMotion field: row = frame of the first clip, col = frame of
// the second.
struct TransitionCandidate {
  std::int64_t row = 0;
  std::int64_t col = 0;
  float cost = 0.0F;  // DistMotion(row, col)
  bool operator==(const TransitionCandidate&) const = default;
};

// The total order that decides minima: lower cost first, then lower row, then lower col. Ties
// in cost (plateaus) thus resolve the same way however the field is tiled.
bool beats(const TransitionCandidate& a, const TransitionCandidate& b);

// Collects the candidates of one rows x cols field from its tiles, given in any order and from
// several threads at once. Tiles must not overlap. Local minima whose neighbourhood crosses a
// tile edge are decided in finish() from the below-threshold cells kept along tile edges, so
// the result equals a scan of the whole field exactly. Memory: the candidates plus the
// below-threshold cells within `neighbourhoodRadius` of a tile edge.
class TransitionCandidateSearch {
 public:
  TransitionCandidateSearch(std::int64_t rows, std::int64_t cols, const TransitionOptions& options);
  ~TransitionCandidateSearch();
  TransitionCandidateSearch(const TransitionCandidateSearch&) = delete;
  TransitionCandidateSearch& operator=(const TransitionCandidateSearch&) = delete;

  void consume(const SimilarityTile& tile);  // thread-safe
  // Cells held so far (candidates and edge-band cells, 24 bytes each): the memory it uses.
  std::size_t retainedCells() const;
  // Candidates sorted by beats(); at most one in BestPair mode, at most maxEdgesPerPair if set.
  std::vector<TransitionCandidate> finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Direct scan of a whole field (the reference the tiled search is tested against). NaN entries
// are not candidates and never disqualify a neighbour.
std::vector<TransitionCandidate> findTransitionCandidates(const SimilarityTile& wholeField,
                                                          const TransitionOptions& options);
std::vector<TransitionCandidate> findTransitionCandidates(const SimilarityMatrix& matrix,
                                                          const TransitionOptions& options);

// Streams the DistMotion field of (a, b) through visitSimilarityTiles.
Result<std::vector<TransitionCandidate>> findTransitionCandidates(
    const PoseFeatures& a, const PoseFeatures& b, const TransitionOptions& options,
    const ProgressReporter& progress = {});

// A directed transition: after frame `sourceFrame` of clip `sourceClip`, playback continues as
// if at frame `targetFrame` of `targetClip`, i.e. the next frame shown is targetFrame + 1.
struct TransitionEdge {
  int sourceClip = 0;
  std::int64_t sourceFrame = 0;
  int targetClip = 0;
  std::int64_t targetFrame = 0;
  float cost = 0.0F;  // DistMotion(sourceFrame, targetFrame)
  bool operator==(const TransitionEdge&) const = default;
};

// Every ordered pair of distinct clips. DistMotion is symmetric, so each unordered pair's field
// is computed once and yields the edges of both directions. All clips must be extracted with
// the same FeatureSpec and hold at least 2 x window frames. Sorted by source clip, target clip,
// cost, source frame.
Result<std::vector<TransitionEdge>> findTransitionEdges(std::span<const PoseFeatures> clips,
                                                        const TransitionOptions& options,
                                                        const ProgressReporter& progress = {});

}  // namespace segue
