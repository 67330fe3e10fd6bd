// Five-point natural cubic spline across each seam of a stitched track.

#include "segue/analysis/ConnectionSmoothing.h"

#include <algorithm>
#include <array>
#include <string>

namespace segue {
namespace {

// Frames a segment of `length` can give one seam: the replaced run plus two control frames
// (length - 2), and half of that when a seam at its other end needs frames too, so that neither
// seam's control frames fall inside the other's replaced run (n1 + n2 <= length - 2).
std::int64_t framesAvailable(std::int64_t length, bool sharedWithAnotherSeam) {
  std::int64_t available = length - 2;
  if (sharedWithAnotherSeam) available /= 2;
  return std::max<std::int64_t>(available, 0);
}

// The spline is linear in its values, so each replaced frame is a fixed weighted sum of the five
// control values; the weights depend only on n.
struct SplineWeights {
  int replaced = 0;                            // n
  std::vector<std::array<double, 5>> weights;  // 2n rows: frames k - n + 1 .. k + n
};

SplineWeights splineWeights(int n) {
  SplineWeights result;
  result.replaced = n;
  // Times relative to k.
  const double times[5] = {-n - 1.0, -static_cast<double>(n), 0.5, n + 1.0, n + 2.0};
  for (int offset = -n + 1; offset <= n; ++offset) {
    std::array<double, 5> row{};
    for (int c = 0; c < 5; ++c) {
      double unit[5] = {0, 0, 0, 0, 0};
      unit[c] = 1.0;
      row[static_cast<std::size_t>(c)] = naturalCubicSpline5(times, unit, offset);
    }
    result.weights.push_back(row);
  }
  return result;
}

bool present(const SkeletonTrack& track, std::int64_t frame, int joint) {
  return track.states(frame)[static_cast<std::size_t>(joint)] != TrackingState::NotTracked &&
         track.position(frame, joint).allFinite();
}

}  // namespace

Status ConnectionSmoothingOptions::validate() const {
  if (replacedFrames < 0 || replacedFrames > 10000) {
    return Status(StatusCode::InvalidArgument,
                  "frames replaced on each side of a seam must lie in 0..10000, got " +
                      std::to_string(replacedFrames));
  }
  return Status::ok();
}

double naturalCubicSpline5(const double (&times)[5], const double (&values)[5], double t) {
  double h[4];
  for (int i = 0; i < 4; ++i)
    h[i] = times[i + 1] - times[i];
  // Second derivatives M1..M3 (M0 = M4 = 0, the natural end conditions) from the tridiagonal
  // system h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (slope[i] - slope[i-1]).
  double slope[4];
  for (int i = 0; i < 4; ++i)
    slope[i] = (values[i + 1] - values[i]) / h[i];
  double diagonal[3];
  double rhs[3];
  for (int i = 0; i < 3; ++i) {
    diagonal[i] = 2.0 * (h[i] + h[i + 1]);
    rhs[i] = 6.0 * (slope[i + 1] - slope[i]);
  }
  // Thomas algorithm: sub-diagonal h[1], h[2]; super-diagonal h[1], h[2].
  for (int i = 1; i < 3; ++i) {
    const double factor = h[i] / diagonal[i - 1];
    diagonal[i] -= factor * h[i];
    rhs[i] -= factor * rhs[i - 1];
  }
  double m[5] = {0, 0, 0, 0, 0};
  m[3] = rhs[2] / diagonal[2];
  m[2] = (rhs[1] - h[2] * m[3]) / diagonal[1];
  m[1] = (rhs[0] - h[1] * m[2]) / diagonal[0];

  int i = 0;
  while (i < 3 && t > times[i + 1])
    ++i;
  const double left = times[i + 1] - t;
  const double right = t - times[i];
  return m[i] * left * left * left / (6.0 * h[i]) +
         m[i + 1] * right * right * right / (6.0 * h[i]) +
         (values[i] / h[i] - m[i] * h[i] / 6.0) * left +
         (values[i + 1] / h[i] - m[i + 1] * h[i] / 6.0) * right;
}

Result<std::vector<SeamSmoothing>> smoothConnections(SkeletonTrack& track,
                                                     std::span<const std::int64_t> seams,
                                                     const ConnectionSmoothingOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  const std::int64_t frames = track.frameCount();
  for (std::size_t s = 0; s < seams.size(); ++s) {
    if (seams[s] < 0 || seams[s] + 1 >= frames || (s > 0 && seams[s] <= seams[s - 1])) {
      return Status(StatusCode::InvalidArgument,
                    "seam " + std::to_string(s) + " after frame " + std::to_string(seams[s]) +
                        ": seams must increase and lie in 0.." + std::to_string(frames - 2),
                    Location{.frame = seams[s], .field = "track " + track.name()});
    }
  }

  std::vector<SeamSmoothing> applied;
  applied.reserve(seams.size());
  for (std::size_t s = 0; s < seams.size(); ++s) {
    const std::int64_t k = seams[s];
    const std::int64_t before = s == 0 ? k + 1 : k - seams[s - 1];
    const std::int64_t after = (s + 1 == seams.size() ? frames - 1 : seams[s + 1]) - k;
    const std::int64_t n =
        std::min<std::int64_t>({options.replacedFrames, framesAvailable(before, s > 0),
                                framesAvailable(after, s + 1 < seams.size())});
    applied.push_back({k, static_cast<int>(n), 0});
  }

  // Control values are read from an untouched copy so that neighbouring seams stay independent.
  const SkeletonTrack raw = track;
  std::vector<SplineWeights> cache;
  for (SeamSmoothing& seam : applied) {
    const int n = seam.replacedEachSide;
    if (n == 0) continue;
    auto cached = std::find_if(cache.begin(), cache.end(),
                               [n](const SplineWeights& w) { return w.replaced == n; });
    if (cached == cache.end()) {
      cache.push_back(splineWeights(n));
      cached = cache.end() - 1;
    }
    const std::int64_t k = seam.seamFrame;
    const std::int64_t controlFrames[6] = {k - n - 1, k - n, k, k + 1, k + n + 1, k + n + 2};
    for (int joint = 0; joint < track.jointCount(); ++joint) {
      const bool usable = std::all_of(std::begin(controlFrames), std::end(controlFrames),
                                      [&](std::int64_t f) { return present(raw, f, joint); });
      if (!usable) continue;
      ++seam.jointsSmoothed;
      const Eigen::Vector3d control[5] = {
          raw.position(controlFrames[0], joint).cast<double>(),
          raw.position(controlFrames[1], joint).cast<double>(),
          0.5 * (raw.position(k, joint).cast<double>() + raw.position(k + 1, joint).cast<double>()),
          raw.position(controlFrames[4], joint).cast<double>(),
          raw.position(controlFrames[5], joint).cast<double>()};
      for (int row = 0; row < 2 * n; ++row) {
        const std::array<double, 5>& w = cached->weights[static_cast<std::size_t>(row)];
        Eigen::Vector3d value = Eigen::Vector3d::Zero();
        for (int c = 0; c < 5; ++c)
          value += w[static_cast<std::size_t>(c)] * control[c];
        track.position(k - n + 1 + row, joint) = value.cast<float>();
      }
    }
    if (seam.jointsSmoothed == 0) seam.replacedEachSide = 0;  // nothing was replaced
  }
  return applied;
}

}  // namespace segue
