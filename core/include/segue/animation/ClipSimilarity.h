#pragma once
// How alike two animations are, as the transition paper uses it for the blend weight: the cosine
// similarity of their motion-state vectors (eq. 4-6, with the square roots eq. 6 lost in print).
//
// The vectors compared (docs/animation.md, "Similarity"): a clip's states s_i are its
// consecutive frame pairs (m_i, m_i+1) (eq. 5); a state is represented by the displacement of
// every non-root joint relative to the root, m_i+1 - m_i. Both clips are first resampled to the
// same number of states over their normalised time, so clip k's state i sits at the same phase
// in both; the vector of a clip is its states one after the other.

#include <span>
#include <vector>

#include "segue/animation/Clip.h"
#include "segue/util/Status.h"

namespace segue {

struct ClipSimilarityOptions {
  // States per clip for a pair; 0: the shorter clip's own number of states (frames - 1).
  int states = 0;
  Status validate() const;
};

// The motion-state vector of `clip` with `states` states: states x (joints - 1) x 3 floats.
// Uses the clip's source positions where it has them, else its rig positions.
std::vector<float> motionStateVector(const Clip& clip, int states);

// a.b / (|a| |b|); 0 when either vector is zero (a still clip is like nothing).
double cosineSimilarity(std::span<const float> a, std::span<const float> b);

// Cosine similarity of every ordered clip pair of a library (symmetric, 1 on the diagonal for
// any moving clip), computed once and looked up at each trigger.
class ClipSimilarity {
 public:
  static Result<ClipSimilarity> compute(const ClipLibrary& library,
                                        const ClipSimilarityOptions& options = {});
  // A matrix given directly (row-major size x size, values in [-1, 1]).
  static Result<ClipSimilarity> fromMatrix(int size, std::vector<double> cosine);

  int size() const { return size_; }
  double cosine(int source, int target) const {
    return cosine_[static_cast<std::size_t>(source) * static_cast<std::size_t>(size_) +
                   static_cast<std::size_t>(target)];
  }
  const ClipSimilarityOptions& options() const { return options_; }

 private:
  int size_ = 0;
  std::vector<double> cosine_;
  ClipSimilarityOptions options_;
};

}  // namespace segue
