#include "segue/fitting/PersonSilhouette.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace segue {
namespace {

// A cell with no person: farther than any grid is wide, and finite so the envelope stays exact.
constexpr float kFar = 1e10F;

// Exact squared Euclidean distance transform of one row or column (Felzenszwalb and
// Huttenlocher 2012): the lower envelope of the parabolas rooted at every sample.
void distanceTransform1d(const std::vector<float>& f, std::vector<float>& d, std::vector<int>& v,
                         std::vector<float>& z) {
  const int n = static_cast<int>(f.size());
  constexpr float kInf = std::numeric_limits<float>::infinity();
  auto at = [](auto& values, int i) -> auto& {
    return values[static_cast<std::size_t>(i)];
  };
  int k = 0;
  at(v, 0) = 0;
  at(z, 0) = -kInf;
  at(z, 1) = kInf;
  for (int q = 1; q < n; ++q) {
    float s = 0.0F;
    while (true) {
      const int p = at(v, k);
      s = ((at(f, q) + static_cast<float>(q) * static_cast<float>(q)) -
           (at(f, p) + static_cast<float>(p) * static_cast<float>(p))) /
          (2.0F * static_cast<float>(q - p));
      if (s > at(z, k)) break;  // always true at k == 0, whose boundary is -infinity
      --k;
    }
    ++k;
    at(v, k) = q;
    at(z, k) = s;
    at(z, k + 1) = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (at(z, k + 1) < static_cast<float>(q))
      ++k;
    const float dq = static_cast<float>(q - at(v, k));
    at(d, q) = dq * dq + at(f, at(v, k));
  }
}

}  // namespace

PersonSilhouette PersonSilhouette::fromPoints(PointSetView points, const Intrinsics& intrinsics,
                                              int cellPixels, int dilateCells) {
  PersonSilhouette out;
  if (points.empty()) return out;
  out.intrinsics_ = intrinsics;
  out.cellPixels_ = std::max(1, cellPixels);
  out.widthCells_ = (intrinsics.width + out.cellPixels_ - 1) / out.cellPixels_;
  out.heightCells_ = (intrinsics.height + out.cellPixels_ - 1) / out.cellPixels_;
  const int w = out.widthCells_, h = out.heightCells_;
  std::vector<std::uint8_t> person(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  bool any = false;
  for (std::size_t i = 0; i < points.size; ++i) {
    const float z = points.z[i];
    if (!(z > 0.05F)) continue;
    const double u = intrinsics.fx * points.x[i] / z + intrinsics.cx;
    const double v = intrinsics.fy * points.y[i] / z + intrinsics.cy;
    const int cu = static_cast<int>(std::floor(u / out.cellPixels_));
    const int cv = static_cast<int>(std::floor(v / out.cellPixels_));
    if (cu < 0 || cv < 0 || cu >= w || cv >= h) continue;
    for (int dv = -dilateCells; dv <= dilateCells; ++dv) {
      for (int du = -dilateCells; du <= dilateCells; ++du) {
        const int uu = cu + du, vv = cv + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        person[static_cast<std::size_t>(vv) * static_cast<std::size_t>(w) +
               static_cast<std::size_t>(uu)] = 1;
      }
    }
    any = true;
  }
  if (!any) return out;

  std::vector<float> grid(person.size());
  for (std::size_t i = 0; i < person.size(); ++i)
    grid[i] = person[i] != 0 ? 0.0F : kFar;
  const int longest = std::max(w, h);
  std::vector<float> f(static_cast<std::size_t>(longest)), d(static_cast<std::size_t>(longest));
  std::vector<int> v(static_cast<std::size_t>(longest));
  std::vector<float> z(static_cast<std::size_t>(longest) + 1);
  for (int x = 0; x < w; ++x) {  // columns
    f.resize(static_cast<std::size_t>(h));
    d.resize(static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y)
      f[static_cast<std::size_t>(y)] =
          grid[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
               static_cast<std::size_t>(x)];
    distanceTransform1d(f, d, v, z);
    for (int y = 0; y < h; ++y)
      grid[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
           static_cast<std::size_t>(x)] = d[static_cast<std::size_t>(y)];
  }
  f.resize(static_cast<std::size_t>(w));
  d.resize(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {  // rows
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    std::copy_n(grid.begin() + static_cast<std::ptrdiff_t>(row), w, f.begin());
    distanceTransform1d(f, d, v, z);
    for (int x = 0; x < w; ++x)
      grid[row + static_cast<std::size_t>(x)] = std::sqrt(d[static_cast<std::size_t>(x)]);
  }
  out.distanceCells_ = std::move(grid);
  return out;
}

bool PersonSilhouette::isPerson(int cellU, int cellV) const {
  if (cellU < 0 || cellV < 0 || cellU >= widthCells_ || cellV >= heightCells_) return false;
  return distanceCells_[static_cast<std::size_t>(cellV) * static_cast<std::size_t>(widthCells_) +
                        static_cast<std::size_t>(cellU)] == 0.0F;
}

float PersonSilhouette::distance(const Eigen::Vector3f& point, Eigen::Vector3f* gradient) const {
  if (gradient != nullptr) gradient->setZero();
  if (empty() || !(point.z() > 0.05F)) return 0.0F;
  const float z = point.z();
  const auto fx = static_cast<float>(intrinsics_.fx), fy = static_cast<float>(intrinsics_.fy);
  const auto cell = static_cast<float>(cellPixels_);
  // Continuous cell coordinates with cell centres at integers.
  const float cu = (fx * point.x() / z + static_cast<float>(intrinsics_.cx)) / cell - 0.5F;
  const float cv = (fy * point.y() / z + static_cast<float>(intrinsics_.cy)) / cell - 0.5F;
  // Outside the image the camera saw nothing, free space included: a body part there (legs
  // below the bottom edge of a close-up) is not contradicted.
  const float maxU = static_cast<float>(widthCells_ - 1),
              maxV = static_cast<float>(heightCells_ - 1);
  if (cu < -0.5F || cv < -0.5F || cu > maxU + 0.5F || cv > maxV + 0.5F) return 0.0F;
  const float u = std::clamp(cu, 0.0F, maxU), v = std::clamp(cv, 0.0F, maxV);
  const int u0 = std::max(0, std::min(static_cast<int>(std::floor(u)), widthCells_ - 2));
  const int v0 = std::max(0, std::min(static_cast<int>(std::floor(v)), heightCells_ - 2));
  const int u1 = std::min(u0 + 1, widthCells_ - 1), v1 = std::min(v0 + 1, heightCells_ - 1);
  const float a = u - static_cast<float>(u0), b = v - static_cast<float>(v0);
  auto at = [&](int x, int y) {
    return distanceCells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(widthCells_) +
                          static_cast<std::size_t>(x)];
  };
  const float d00 = at(u0, v0), d10 = at(u1, v0), d01 = at(u0, v1), d11 = at(u1, v1);
  const float value = (1 - a) * (1 - b) * d00 + a * (1 - b) * d10 + (1 - a) * b * d01 + a * b * d11;
  const float dU = (1 - b) * (d10 - d00) + b * (d11 - d01);
  const float dV = (1 - a) * (d01 - d00) + a * (d11 - d10);
  if (value <= 0.0F) return 0.0F;
  // Metres at depth z: one cell spans cell * z / f metres.
  const float metresPerCell = cell * z / fx;
  if (gradient != nullptr) {
    // d(cu)/dp = fx / (z cell) * (1, 0, -x/z); d(cv)/dp = fy / (z cell) * (0, 1, -y/z).
    const float su = fx / (z * cell), sv = fy / (z * cell);
    const Eigen::Vector3f dCells(dU * su, dV * sv,
                                 -dU * su * point.x() / z - dV * sv * point.y() / z);
    *gradient = metresPerCell * dCells + Eigen::Vector3f(0.0F, 0.0F, value * cell / fx);
  }
  return value * metresPerCell;
}

}  // namespace segue
