#include "segue/synth/DepthRenderer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "segue/synth/Random.h"

namespace segue {
namespace {

using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;

Status invalid(const std::string& message) {
  return Status(StatusCode::InvalidArgument, "depth noise: " + message);
}

// Pixel rectangle [u0, u1] x [v0, v1] that holds the primitive's image: the projected corners
// of its bounding box (the image of a box in front of the camera is the hull of its corners).
std::array<int, 4> projectedBox(const BodyPrimitive& primitive, const Intrinsics& k) {
  Vector3d low;
  Vector3d high;
  primitive.bounds(low, high);
  const std::array<int, 4> everything{0, k.width - 1, 0, k.height - 1};
  if (low.z() <= 1e-3) return everything;  // reaches behind the camera: test every pixel
  double uMin = std::numeric_limits<double>::max();
  double uMax = std::numeric_limits<double>::lowest();
  double vMin = uMin;
  double vMax = uMax;
  for (int corner = 0; corner < 8; ++corner) {
    const Vector3d p((corner & 1) != 0 ? high.x() : low.x(), (corner & 2) != 0 ? high.y() : low.y(),
                     (corner & 4) != 0 ? high.z() : low.z());
    const double u = k.fx * p.x() / p.z() + k.cx;
    const double v = k.fy * p.y() / p.z() + k.cy;
    uMin = std::min(uMin, u);
    uMax = std::max(uMax, u);
    vMin = std::min(vMin, v);
    vMax = std::max(vMax, v);
  }
  auto clampTo = [](double x, int hi) {
    return static_cast<int>(std::clamp(x, -1.0, static_cast<double>(hi) + 1.0));
  };
  return {clampTo(std::floor(uMin) - 1.0, k.width - 1), clampTo(std::ceil(uMax) + 1.0, k.width - 1),
          clampTo(std::floor(vMin) - 1.0, k.height - 1),
          clampTo(std::ceil(vMax) + 1.0, k.height - 1)};
}

// Nearest surface along every pixel's ray. Rows are independent, so they run in parallel.
void castRays(const Intrinsics& k, const RenderScene& scene, const DepthNoiseParameters& noise,
              std::span<const std::array<int, 4>> boxes, std::span<std::int16_t> surfaces,
              std::span<float> depth, std::span<float> incidence) {
  const int width = k.width;
  const int height = k.height;
  const int bodyCount = static_cast<int>(scene.body.size());
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < height; ++v) {
    // Primitives whose image reaches this row, so each pixel tests only those near it.
    std::array<std::uint16_t, RenderScene::kMaxPrimitives> rowCandidates{};
    int candidateCount = 0;
    for (int i = 0; i < bodyCount; ++i) {
      const auto& box = boxes[static_cast<std::size_t>(i)];
      if (v >= box[2] && v <= box[3]) {
        rowCandidates[static_cast<std::size_t>(candidateCount++)] = static_cast<std::uint16_t>(i);
      }
    }
    const double y = (v - k.cy) / k.fy;
    const Vector3d origin = Vector3d::Zero();
    for (int u = 0; u < width; ++u) {
      const Vector3d direction((u - k.cx) / k.fx, y, 1.0);  // z = 1: t is the depth
      double best = std::numeric_limits<double>::infinity();
      Vector3d normal = Vector3d::Zero();
      int label = RenderWorkspace::kNoSurface;
      RayHit hit;
      for (std::size_t p = 0; p < scene.planes.size(); ++p) {
        if (intersectPlane(origin, direction, scene.planes[p], 0.0, hit) && hit.t < best) {
          best = hit.t;
          normal = hit.normal;
          label = bodyCount + static_cast<int>(p);
        }
      }
      for (std::size_t s = 0; s < scene.solids.size(); ++s) {
        if (intersectSolid(origin, direction, scene.solids[s], 0.0, hit) && hit.t < best) {
          best = hit.t;
          normal = hit.normal;
          label = bodyCount + static_cast<int>(scene.planes.size() + s);
        }
      }
      for (int c = 0; c < candidateCount; ++c) {
        const int i = rowCandidates[static_cast<std::size_t>(c)];
        const auto& box = boxes[static_cast<std::size_t>(i)];
        if (u < box[0] || u > box[1]) continue;
        if (intersectPrimitive(origin, direction, scene.body[static_cast<std::size_t>(i)], 0.0,
                               hit) &&
            hit.t < best) {
          best = hit.t;
          normal = hit.normal;
          label = i;
        }
      }
      const std::size_t index = static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                                static_cast<std::size_t>(u);
      if (label == RenderWorkspace::kNoSurface || best < noise.minRangeMetres ||
          best > noise.maxRangeMetres) {
        surfaces[index] = RenderWorkspace::kNoSurface;
        depth[index] = 0.0F;
        incidence[index] = 0.0F;
        continue;
      }
      surfaces[index] = static_cast<std::int16_t>(label);
      depth[index] = static_cast<float>(best);
      incidence[index] = static_cast<float>(std::abs(normal.dot(direction)) / direction.norm());
    }
  }
}

// Smooth unit-variance noise: bilinear interpolation of normals on a coarse grid, divided by
// the interpolation's own spread so every pixel has variance 1. The weights depend only on the
// column (or row), so they are tabulated once per frame.
struct GridAxis {
  std::vector<int> cell;              // grid cell left of (above) each pixel
  std::vector<double> weight;         // share of the next node
  std::vector<double> inverseSpread;  // 1 / sqrt((1 - w)^2 + w^2)

  void build(int pixels, double spacing) {
    cell.resize(static_cast<std::size_t>(pixels));
    weight.resize(cell.size());
    inverseSpread.resize(cell.size());
    for (int p = 0; p < pixels; ++p) {
      const double g = p / spacing;
      const auto i = static_cast<std::size_t>(p);
      cell[i] = static_cast<int>(g);
      weight[i] = g - cell[i];
      inverseSpread[i] =
          1.0 / std::sqrt((1.0 - weight[i]) * (1.0 - weight[i]) + weight[i] * weight[i]);
    }
  }
};

// Positive values only: round half up, without a libm call.
inline double roundPositive(double x) {
  return std::floor(x + 0.5);
}

}  // namespace

Status DepthNoiseParameters::validate() const {
  if (!(minRangeMetres >= 0.05 && maxRangeMetres > minRangeMetres && maxRangeMetres <= 65.0)) {
    return invalid("range must satisfy 0.05 <= min < max <= 65 m");
  }
  if (!(axialNoisePerMetre >= 0.0 && axialNoisePerMetre <= 0.05)) {
    return invalid("axial noise coefficient must be in 0..0.05 /m");
  }
  if (!(correlatedFraction >= 0.0 && correlatedFraction <= 1.0)) {
    return invalid("correlated fraction must be in 0..1");
  }
  if (!(correlationPixels >= 1.0 && correlationPixels <= 64.0)) {
    return invalid("correlation length must be in 1..64 pixels");
  }
  if (disparityQuantisation && !(inverseDepthStep > 0.0 && inverseDepthStep <= 0.1)) {
    return invalid("inverse depth step must be in (0, 0.1] /m");
  }
  if (!(maxIncidenceDegrees > 0.0 && maxIncidenceDegrees <= 90.0)) {
    return invalid("maximum incidence must be in (0, 90] deg");
  }
  if (!(edgeJumpMetres > 0.0)) return invalid("edge jump must be positive");
  if (edgeBandPixels < 0 || edgeBandPixels > 5) return invalid("edge band must be 0..5 pixels");
  if (!(edgeDropProbability >= 0.0 && edgeDropProbability <= 1.0)) {
    return invalid("edge drop probability must be in 0..1");
  }
  if (!(std::abs(projectorBaselineMetres) <= 0.5))
    return invalid("projector baseline beyond 0.5 m");
  if (!(dropoutProbability >= 0.0 && dropoutProbability < 1.0)) {
    return invalid("dropout probability must be in [0, 1)");
  }
  return Status::ok();
}

Status RenderScene::validate() const {
  if (body.size() > static_cast<std::size_t>(kMaxPrimitives)) {
    return Status(StatusCode::InvalidArgument, "a render scene holds at most 256 primitives");
  }
  if (body.size() + planes.size() + solids.size() > 32000) {
    return Status(StatusCode::InvalidArgument, "too many planes or solids in a render scene");
  }
  return Status::ok();
}

void RenderWorkspace::resize(int width, int height) {
  width_ = width;
  height_ = height;
  const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  surfaces_.resize(pixels);
  exactDepth_.resize(pixels);
  incidence_.resize(pixels);
}

void renderDepth(const Intrinsics& k, const RenderScene& scene, const DepthNoiseParameters& noise,
                 std::uint64_t seed, std::int64_t frame, RenderWorkspace& workspace,
                 DepthFrame& out) {
  assert(scene.validate().isOk() && k.validate().isOk());
  workspace.resize(k.width, k.height);
  workspace.primitiveBoxes_.resize(scene.body.size());
  for (std::size_t i = 0; i < scene.body.size(); ++i) {
    workspace.primitiveBoxes_[i] = projectedBox(scene.body[i], k);
  }
  castRays(k, scene, noise, workspace.primitiveBoxes_, workspace.surfaces_, workspace.exactDepth_,
           workspace.incidence_);

  const auto pixels = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
  if (out.millimetres().size() != pixels || !(out.intrinsics() == k)) {
    out = DepthFrame(k);
  }
  auto millimetres = out.millimetres();
  const std::span<const float> exact = workspace.exactDepth_;
  const int width = k.width;
  const int height = k.height;
  auto toMillimetres = [](double z) {
    return static_cast<std::uint16_t>(std::clamp(roundPositive(z * 1000.0), 1.0, 65535.0));
  };

  if (!noise.enabled) {
    for (std::size_t i = 0; i < exact.size(); ++i) {
      millimetres[i] = exact[i] > 0.0F ? toMillimetres(exact[i]) : 0;
    }
    return;
  }

  // The smooth part of the noise: one grid of normals per frame, drawn in a fixed order.
  const double spacing = noise.correlationPixels;
  const int gridWidth = static_cast<int>(std::floor((width - 1) / spacing)) + 2;
  const int gridHeight = static_cast<int>(std::floor((height - 1) / spacing)) + 2;
  workspace.smoothField_.resize(static_cast<std::size_t>(gridWidth) *
                                static_cast<std::size_t>(gridHeight));
  {
    Xoshiro256 fieldRng(
        streamSeed(seed, SynthStream::DepthField, static_cast<std::uint64_t>(frame)));
    for (float& node : workspace.smoothField_)
      node = static_cast<float>(fieldRng.normal());
  }
  const std::span<const float> field = workspace.smoothField_;
  workspace.inverseDepth_.resize(exact.size());
  const std::span<float> inverseDepth = workspace.inverseDepth_;
  GridAxis columns;
  GridAxis rows;
  columns.build(width, spacing);
  rows.build(height, spacing);
  const std::span<const float> incidence = workspace.incidence_;
  const double cosMax = std::cos(noise.maxIncidenceDegrees * kDeg);
  const double whiteShare = std::sqrt(1.0 - noise.correlatedFraction);
  const double smoothShare = std::sqrt(noise.correlatedFraction);
  const double shadowScale = k.fx * std::abs(noise.projectorBaselineMetres);
  const int shadowDirection = noise.projectorBaselineMetres >= 0.0 ? 1 : -1;
  const int band = noise.edgeBandPixels;

#pragma omp parallel for schedule(static)
  for (int v = 0; v < height; ++v) {
    Xoshiro256 rng(streamSeed(seed, SynthStream::DepthNoise, static_cast<std::uint64_t>(frame),
                              static_cast<std::uint64_t>(v)));
    const auto sv = static_cast<std::size_t>(v);
    const double b = rows.weight[sv];
    const float* fieldTop = field.data() + static_cast<std::size_t>(rows.cell[sv]) *
                                               static_cast<std::size_t>(gridWidth);
    const float* fieldBottom = fieldTop + gridWidth;
    const std::size_t rowStart = static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    // Inverse depths of the row (0 where none): the shadow test compares them many times.
    float* inverse = inverseDepth.data() + rowStart;
    float rowInverseMax = 0.0F;
    for (int u = 0; u < width; ++u) {
      const float z = exact[rowStart + static_cast<std::size_t>(u)];
      inverse[u] = z > 0.0F ? 1.0F / z : 0.0F;
      rowInverseMax = std::max(rowInverseMax, inverse[u]);
    }
    for (int u = 0; u < width; ++u) {
      const std::size_t index = rowStart + static_cast<std::size_t>(u);
      // Same draws for every pixel, so the stream's use does not depend on the scene.
      const double white = rng.normal();
      const double edgeDraw = rng.uniform();
      const double dropDraw = rng.uniform();
      millimetres[index] = 0;
      const double z = exact[index];
      if (z <= 0.0) continue;
      if (incidence[index] < cosMax) continue;  // grazing: the pattern is too stretched
      if (dropDraw < noise.dropoutProbability) continue;

      // Projector shadow: a nearer surface at u' blocks the projector's ray to this point when
      // it lies within f b (1/z' - 1/z) pixels on the projector's side.
      bool shadowed = false;
      if (shadowScale > 0.0) {
        // Nearer means a larger inverse depth; no reading (0) never blocks.
        const float own = inverse[u];
        const int reach = static_cast<int>(shadowScale * (rowInverseMax - own));
        for (int step = 1; step <= reach && !shadowed; ++step) {
          const int other = u + shadowDirection * step;
          if (other < 0 || other >= width) break;
          shadowed = step <= shadowScale * (inverse[other] - own);
        }
      }
      if (shadowed) continue;

      // Silhouette edges: the correlation window straddles two depths and finds no match.
      if (band > 0 && edgeDraw < noise.edgeDropProbability) {
        bool edge = false;
        for (int dv = -band; dv <= band && !edge; ++dv) {
          const int vv = v + dv;
          if (vv < 0 || vv >= height) continue;
          for (int du = -band; du <= band && !edge; ++du) {
            const int uu = u + du;
            if (uu < 0 || uu >= width || (du == 0 && dv == 0)) continue;
            const double zn = exact[static_cast<std::size_t>(vv) * static_cast<std::size_t>(width) +
                                    static_cast<std::size_t>(uu)];
            edge = zn <= 0.0 || std::abs(zn - z) > noise.edgeJumpMetres;
          }
        }
        if (edge) continue;
      }

      double unit = whiteShare * white;
      if (smoothShare > 0.0) {
        const auto su = static_cast<std::size_t>(u);
        const auto i = static_cast<std::size_t>(columns.cell[su]);
        const double a = columns.weight[su];
        const double top = (1.0 - a) * fieldTop[i] + a * fieldTop[i + 1];
        const double bottom = (1.0 - a) * fieldBottom[i] + a * fieldBottom[i + 1];
        const double smooth =
            ((1.0 - b) * top + b * bottom) * columns.inverseSpread[su] * rows.inverseSpread[sv];
        unit += smoothShare * smooth;
      }
      const double measured = noise.quantise(z + noise.sigmaAt(z) * unit);
      if (measured <= 0.0) continue;
      millimetres[index] = toMillimetres(measured);
    }
  }
}

}  // namespace segue
