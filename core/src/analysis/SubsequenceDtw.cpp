#include "segue/analysis/SubsequenceDtw.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace segue {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

DtwTemplateSet DtwTemplateSet::build(std::span<const float* const> windows,
                                     std::span<const int> classes, int classCount, int length,
                                     int points) {
  DtwTemplateSet set;
  set.classes_.assign(classes.begin(), classes.end());
  set.classCount_ = classCount;
  set.length_ = length;
  set.points_ = points;
  const auto poses = static_cast<std::size_t>(set.poseCount());
  set.coordinates_.resize(static_cast<std::size_t>(points) * 3 * poses);
  // Transposed: pose q of template t is column t * length + q of each landmark axis's row.
  for (std::size_t t = 0; t < windows.size(); ++t) {
    for (int q = 0; q < length; ++q) {
      const float* pose =
          windows[t] + static_cast<std::size_t>(q) * 3 * static_cast<std::size_t>(points);
      const std::size_t column = t * static_cast<std::size_t>(length) + static_cast<std::size_t>(q);
      for (std::size_t entry = 0; entry < static_cast<std::size_t>(points) * 3; ++entry)
        set.coordinates_[entry * poses + column] = pose[entry];
    }
  }
  return set;
}

SubsequenceDtw::SubsequenceDtw(const DtwTemplateSet& templates, int stride, int nearest)
    : templates_(&templates), stride_(std::max(stride, 1)), nearest_(std::max(nearest, 1)) {
  const auto poses = static_cast<std::size_t>(templates.poseCount());
  distances_.assign(poses, 0.0F);
  columns_.assign(static_cast<std::size_t>(stride_) * poses, kInfinity);
  perClass_.assign(
      static_cast<std::size_t>(templates.classCount()) * static_cast<std::size_t>(nearest_),
      kInfinity);
  classSizes_.assign(static_cast<std::size_t>(templates.classCount()), 0);
  for (int t = 0; t < templates.templateCount(); ++t)
    ++classSizes_[static_cast<std::size_t>(templates.classOf(t))];
}

void SubsequenceDtw::poseDistances(const float* pose) {
  // Landmark by landmark over all template poses at once: the loop over poses is contiguous and
  // vectorises (sqrt included, with -fno-math-errno).
  const auto poses = static_cast<std::size_t>(templates_->poseCount());
  const int points = templates_->points();
  float* out = distances_.data();
  std::fill(distances_.begin(), distances_.end(), 0.0F);
  for (int p = 0; p < points; ++p) {
    const float x = pose[3 * p];
    const float y = pose[3 * p + 1];
    const float z = pose[3 * p + 2];
    const float* tx = templates_->coordinates(p, 0);
    const float* ty = templates_->coordinates(p, 1);
    const float* tz = templates_->coordinates(p, 2);
    for (std::size_t q = 0; q < poses; ++q) {
      const float dx = x - tx[q];
      const float dy = y - ty[q];
      const float dz = z - tz[q];
      out[q] += std::sqrt(dx * dx + dy * dy + dz * dz);
    }
  }
  const float perPoint = 1.0F / static_cast<float>(points);
  for (std::size_t q = 0; q < poses; ++q)
    out[q] *= perPoint;
}

void SubsequenceDtw::advanceColumns(std::size_t phase) {
  const auto length = static_cast<std::size_t>(templates_->length());
  const auto count = static_cast<std::size_t>(templates_->templateCount());
  float* columns = columns_.data() + phase * count * length;
  for (std::size_t t = 0; t < count; ++t) {
    float* column = columns + t * length;  // D(t-1, 1..m) in, D(t, 1..m) out
    const float* d = distances_.data() + t * length;
    float left = 0.0F;      // D(t, i-1); D(t, 0) = 0 opens an alignment here
    float diagonal = 0.0F;  // D(t-1, i-1); D(t-1, 0) = 0 too
    for (std::size_t i = 0; i < length; ++i) {
      const float up = column[i];
      const float value = d[i] + std::min(std::min(up, left), diagonal);
      diagonal = up;
      column[i] = value;
      left = value;
    }
  }
}

void SubsequenceDtw::push(const float* pose, std::span<float> costs) {
  const auto phase = static_cast<std::size_t>(pushed_ % static_cast<long long>(stride_));
  ++pushed_;
  const auto length = static_cast<std::size_t>(templates_->length());
  const auto count = static_cast<std::size_t>(templates_->templateCount());
  float* columns = columns_.data() + phase * count * length;
  if (pose == nullptr) {
    // No alignment of this phase continues through a frame without a pose.
    std::fill(columns, columns + count * length, kInfinity);
    std::fill(costs.begin(), costs.end(), kNaN);
    return;
  }
  poseDistances(pose);
  advanceColumns(phase);
  // Per class, the `nearest` lowest costs at the templates' ends, kept sorted.
  const auto k = static_cast<std::size_t>(nearest_);
  std::fill(perClass_.begin(), perClass_.end(), kInfinity);
  for (std::size_t t = 0; t < count; ++t) {
    const auto c = static_cast<std::size_t>(templates_->classOf(static_cast<int>(t)));
    float* best = perClass_.data() + c * k;
    float value = columns[t * length + length - 1];
    if (!(value < best[k - 1])) continue;
    std::size_t slot = k - 1;
    best[slot] = value;
    for (; slot > 0 && best[slot] < best[slot - 1]; --slot)
      std::swap(best[slot], best[slot - 1]);
  }
  const float perPose = 1.0F / static_cast<float>(length);
  for (std::size_t c = 0; c < costs.size() && c < classSizes_.size(); ++c) {
    const std::size_t used = std::min<std::size_t>(k, static_cast<std::size_t>(classSizes_[c]));
    if (used == 0) {
      costs[c] = kNaN;
      continue;
    }
    float sum = 0.0F;
    for (std::size_t i = 0; i < used; ++i)
      sum += perClass_[c * k + i];
    costs[c] = sum / static_cast<float>(used) * perPose;
  }
}

}  // namespace segue
