// The sensor model of the renderer, measured on scenes whose exact depth is known: a flat wall,
// a sphere in front of it, the floor.

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <vector>

#include "segue/synth/DepthRenderer.h"

namespace segue {
namespace {

using Eigen::Vector3d;

struct Rendered {
  DepthFrame depth;
  RenderWorkspace workspace;
};

Rendered render(const std::vector<BodyPrimitive>& body, const std::vector<Plane>& planes,
                const DepthNoiseParameters& noise, std::uint64_t seed = 9, std::int64_t frame = 0) {
  Rendered r;
  renderDepth(Intrinsics::kinectV1(), RenderScene{body, planes}, noise, seed, frame, r.workspace,
              r.depth);
  return r;
}

Plane wallAt(double z) {
  return Plane{{0.0, 0.0, -1.0}, -z};
}

// Only the axial noise: no dropouts, edges, shadows or quantisation.
DepthNoiseParameters axialOnly() {
  DepthNoiseParameters noise;
  noise.disparityQuantisation = false;
  noise.dropoutProbability = 0.0;
  noise.edgeDropProbability = 0.0;
  noise.projectorBaselineMetres = 0.0;
  return noise;
}

// Sample sd of (measured - exact) / sigma(exact) over valid pixels.
double normalisedSpread(const Rendered& r, const DepthNoiseParameters& noise,
                        double extraVariance = 0.0) {
  double sum = 0.0;
  double sum2 = 0.0;
  int count = 0;
  const auto mm = r.depth.millimetres();
  for (std::size_t i = 0; i < mm.size(); ++i) {
    if (mm[i] == 0) continue;
    const double exact = r.workspace.exactDepth()[i];
    const double scale = std::sqrt(noise.sigmaAt(exact) * noise.sigmaAt(exact) + extraVariance);
    const double e = (mm[i] * 0.001 - exact) / scale;
    sum += e;
    sum2 += e * e;
    ++count;
  }
  const double mean = sum / count;
  return std::sqrt(sum2 / count - mean * mean);
}

TEST(DepthNoise, AxialSigmaOnAFlatWallMatchesTheModel) {
  const DepthNoiseParameters noise = axialOnly();
  const Rendered r = render({}, {wallAt(3.0)}, noise);
  EXPECT_EQ(r.depth.validPixelCount(), 640 * 480);
  // sigma = 0.0015 * 9 = 13.5 mm in the middle; measured within 20% (in practice ~2%).
  EXPECT_NEAR(normalisedSpread(r, noise), 1.0, 0.2);
  EXPECT_NEAR(normalisedSpread(r, noise), 1.0, 0.05);
}

TEST(DepthNoise, AxialSigmaGrowsWithTheSquareOfDepth) {
  DepthNoiseParameters noise = axialOnly();
  auto spreadMm = [&](double z) {
    const Rendered r = render({}, {wallAt(z)}, noise);
    double sum2 = 0.0;
    int count = 0;
    // Centre 100 x 100 pixels: depth there is z to within 1%.
    for (int v = 190; v < 290; ++v) {
      for (int u = 270; u < 370; ++u) {
        const double e = r.depth.at(u, v) -
                         1000.0 * r.workspace.exactDepth()[static_cast<std::size_t>(v * 640 + u)];
        sum2 += e * e;
        ++count;
      }
    }
    return std::sqrt(sum2 / count);
  };
  const double at2 = spreadMm(2.0);
  const double at4 = spreadMm(4.0);
  EXPECT_NEAR(at2, 6.0, 1.2);   // 0.0015 * 4 m^2
  EXPECT_NEAR(at4, 24.0, 4.8);  // 0.0015 * 16 m^2
  EXPECT_NEAR(at4 / at2, 4.0, 0.8);
}

TEST(DepthNoise, QuantisedDepthsLieOnTheDisparityGrid) {
  DepthNoiseParameters noise = axialOnly();
  noise.disparityQuantisation = true;
  const Rendered r = render({}, {wallAt(3.0)}, noise);
  const auto mm = r.depth.millimetres();
  int offGrid = 0;
  for (std::uint16_t d : mm) {
    const double steps = 1.0 / (d * 0.001 * noise.inverseDepthStep);
    // Millimetre rounding moves a grid value by at most 0.5 mm: 0.018 steps at 3 m.
    if (std::abs(steps - std::round(steps)) > 0.03) ++offGrid;
  }
  EXPECT_EQ(offGrid, 0);
  // Uniform quantisation adds step^2 / 12 of variance; step = 0.0030711 * 9 = 27.6 mm at 3 m.
  const double step = noise.inverseDepthStep * 9.0;
  EXPECT_NEAR(normalisedSpread(r, noise, step * step / 12.0), 1.0, 0.2);
  EXPECT_NEAR(noise.quantise(1.0),
              1.0 / (std::round(1.0 / noise.inverseDepthStep) * noise.inverseDepthStep), 1e-12);
}

TEST(DepthNoise, SilhouetteEdgesLoseReadings) {
  const std::vector<BodyPrimitive> ball{
      BodyPrimitive::capsule(BodyPart::Head, {0.0, 0.0, 2.0}, {0.0, 0.0, 2.0}, 0.3)};
  DepthNoiseParameters noise = axialOnly();
  noise.maxIncidenceDegrees = 90.0;  // keep the sphere's rim so only edges are tested
  auto edgeMissing = [&](double probability) {
    noise.edgeDropProbability = probability;
    const Rendered r = render(ball, {wallAt(3.5)}, noise);
    int edges = 0;
    int missing = 0;
    const auto exact = r.workspace.exactDepth();
    for (int v = 1; v < 479; ++v) {
      for (int u = 1; u < 639; ++u) {
        const auto i = static_cast<std::size_t>(v * 640 + u);
        bool edge = false;
        for (int dv = -1; dv <= 1; ++dv) {
          for (int du = -1; du <= 1; ++du) {
            edge = edge ||
                   std::abs(exact[i] - exact[static_cast<std::size_t>((v + dv) * 640 + u + du)]) >
                       0.05;
          }
        }
        if (!edge) {
          EXPECT_NE(r.depth.at(u, v), 0) << "no edge at " << u << "," << v;
          continue;
        }
        ++edges;
        missing += r.depth.at(u, v) == 0 ? 1 : 0;
      }
    }
    EXPECT_GT(edges, 1000);  // both sides of a 500 px long silhouette
    return static_cast<double>(missing) / edges;
  };
  EXPECT_NEAR(edgeMissing(0.5), 0.5, 0.05);
  EXPECT_DOUBLE_EQ(edgeMissing(1.0), 1.0);
  EXPECT_DOUBLE_EQ(edgeMissing(0.0), 0.0);
}

TEST(DepthNoise, ProjectorShadowFallsLeftOfNearerObjects) {
  const std::vector<BodyPrimitive> ball{
      BodyPrimitive::capsule(BodyPart::Head, {0.0, 0.0, 2.0}, {0.0, 0.0, 2.0}, 0.3)};
  DepthNoiseParameters noise = axialOnly();
  noise.maxIncidenceDegrees = 90.0;
  noise.projectorBaselineMetres = 0.075;
  const Rendered shadowed = render(ball, {wallAt(3.5)}, noise);
  // In the middle row, wall pixels just left of the ball go dark for f b (1/2 - 1/3.5) px
  // (less the ball's curvature: its silhouette edge is a bit nearer than 2 m).
  int dark = 0;
  int u = 319;
  while (u > 0 && shadowed.workspace.surfaces()[240 * 640 + static_cast<std::size_t>(u)] == 0)
    --u;
  for (; u > 0 && shadowed.depth.at(u, 240) == 0; --u)
    ++dark;
  const double expected = 525.0 * 0.075 * (1.0 / 2.0 - 1.0 / 3.5);
  EXPECT_NEAR(dark, expected, 2.0);
  // The right side keeps its readings.
  int v = 320;
  while (v < 639 && shadowed.workspace.surfaces()[240 * 640 + static_cast<std::size_t>(v)] == 0)
    ++v;
  EXPECT_NE(shadowed.depth.at(v + 1, 240), 0);
  noise.projectorBaselineMetres = 0.0;
  const Rendered lit = render(ball, {wallAt(3.5)}, noise);
  EXPECT_EQ(lit.depth.validPixelCount(), 640 * 480);
}

TEST(DepthNoise, GrazingFloorReturnsNothing) {
  // Camera 1 m above a floor: the angle between the ray and the floor normal passes 78 deg
  // where (v - cy) / fy = tan(12 deg) in the middle column, about row 351.
  DepthNoiseParameters noise = axialOnly();
  const Rendered r = render({}, {Plane{{0.0, -1.0, 0.0}, -1.0}}, noise);
  const double boundary = 239.5 + 525.0 * std::tan(12.0 * M_PI / 180.0);
  for (int v = 240; v < 480; ++v) {
    if (v < boundary - 1.0) {
      EXPECT_EQ(r.depth.at(320, v), 0) << v;
    } else if (v > boundary + 1.0) {
      EXPECT_NE(r.depth.at(320, v), 0) << v;
    }
  }
}

TEST(DepthNoise, DropoutsHaveTheirRate) {
  DepthNoiseParameters noise = axialOnly();
  noise.dropoutProbability = 0.01;
  const Rendered r = render({}, {wallAt(3.0)}, noise);
  const double missing = 1.0 - static_cast<double>(r.depth.validPixelCount()) / (640.0 * 480.0);
  EXPECT_NEAR(missing, 0.01, 0.001);
}

TEST(DepthNoise, NoiseOffGivesExactMillimetres) {
  DepthNoiseParameters noise;
  noise.enabled = false;
  const Rendered r = render({}, {wallAt(3.0)}, noise);
  for (std::uint16_t d : r.depth.millimetres())
    ASSERT_EQ(d, 3000);
}

TEST(DepthNoise, SameFrameSameBitsOnAnyThreadCount) {
  const std::vector<BodyPrimitive> ball{
      BodyPrimitive::capsule(BodyPart::Head, {0.1, 0.0, 2.0}, {-0.2, 0.3, 2.2}, 0.2)};
  const DepthNoiseParameters noise;  // everything on
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Rendered one = render(ball, {wallAt(3.5)}, noise, 77, 12);
  omp_set_num_threads(std::max(2, threads));
  const Rendered many = render(ball, {wallAt(3.5)}, noise, 77, 12);
  omp_set_num_threads(threads);
  EXPECT_TRUE(one.depth == many.depth);
  const Rendered otherFrame = render(ball, {wallAt(3.5)}, noise, 77, 13);
  const Rendered otherSeed = render(ball, {wallAt(3.5)}, noise, 78, 12);
  EXPECT_FALSE(one.depth == otherFrame.depth);
  EXPECT_FALSE(one.depth == otherSeed.depth);
}

}  // namespace
}  // namespace segue
