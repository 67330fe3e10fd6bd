#pragma once
// Open-begin subsequence dynamic time warping of a pose stream against gesture templates: the
// streaming formulation of SPRING (Sakurai, Faloutsos and Yamamuro, "Stream monitoring under the
// time warping distance", ICDE 2007). The baseline a researcher tries first for online gesture
// recognition, measured against the recogniser's window metrics (docs/recognition.md).
//
// Per incoming pose x_t and template y_1..y_m, one column of the accumulated cost is updated:
//   D(t, 0) = 0                     (open begin: an alignment may start at any frame)
//   D(t, i) = d(x_t, y_i) + min(D(t-1, i), D(t, i-1), D(t-1, i-1))
// D(t, m) is the cost of the best alignment of the whole template to a stretch of the stream
// ending at t. No look-ahead: the column needs only the previous one.
//
// Templates are sampled every `stride` frames (the vocabulary's windows). The stream is then
// warped at that rate too: `stride` interleaved columns, frame t updating column t mod stride,
// so that every frame gives a cost and one frame's work is one column per template.

#include <span>
#include <vector>

namespace segue {

// Templates of one length, laid out for the per-frame distances: every template pose's landmarks
// contiguous by landmark and axis, so that the distances of a new pose to all of them vectorise.
class DtwTemplateSet {
 public:
  DtwTemplateSet() = default;
  // `windows[t]`: template t, `length` poses of `points` 3-D landmarks each, oldest first;
  // `classes[t]` in [0, classCount): whose template it is. Sizes must agree (not checked).
  static DtwTemplateSet build(std::span<const float* const> windows, std::span<const int> classes,
                              int classCount, int length, int points);

  bool empty() const { return classes_.empty(); }
  int templateCount() const { return static_cast<int>(classes_.size()); }
  int classCount() const { return classCount_; }
  int length() const { return length_; }
  int points() const { return points_; }
  int classOf(int t) const { return classes_[static_cast<std::size_t>(t)]; }
  // Landmark `p`, axis `axis` of every template pose (template-major, then pose).
  const float* coordinates(int p, int axis) const {
    return coordinates_.data() +
           (static_cast<std::size_t>(p) * 3 + static_cast<std::size_t>(axis)) *
               static_cast<std::size_t>(poseCount());
  }
  int poseCount() const { return templateCount() * length_; }

 private:
  std::vector<float> coordinates_;  // points x 3 x (templates x length)
  std::vector<int> classes_;
  int classCount_ = 0;
  int length_ = 0;
  int points_ = 0;
};

// The streaming state over one template set: per class, the mean of the `nearest` lowest
// alignment costs ending at the current frame, each divided by the template length. A pose's
// distance to a template pose is the mean landmark distance (torso lengths for gesture poses),
// so a cost is in the same units as the landmark metric's window distance and never above it:
// the diagonal alignment of the window ending now is one of the alignments DTW minimises over.
class SubsequenceDtw {
 public:
  SubsequenceDtw() = default;
  // `templates` must outlive this. `stride`: frames between template poses; `nearest` >= 1.
  SubsequenceDtw(const DtwTemplateSet& templates, int stride, int nearest);

  // The next frame: its pose (points x 3 floats), or nullptr when it has none (an alignment
  // cannot pass through it). Writes classCount costs; NaN for a frame without a pose.
  void push(const float* pose, std::span<float> costs);

 private:
  // The distance of `pose` to every template pose (mean landmark distance).
  void poseDistances(const float* pose);
  // One DTW column per template, in the phase of this frame, from the distances.
  void advanceColumns(std::size_t phase);

  const DtwTemplateSet* templates_ = nullptr;
  int stride_ = 1;
  int nearest_ = 1;
  long long pushed_ = 0;
  std::vector<float> distances_;  // templates x length
  std::vector<float> columns_;    // stride x templates x length: D(t, 1..m) of each phase
  std::vector<float> perClass_;   // scratch: per class, its nearest template costs
  std::vector<int> classSizes_;   // templates per class
};

}  // namespace segue
