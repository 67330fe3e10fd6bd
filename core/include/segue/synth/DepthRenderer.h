#pragma once
// Depth images by exact ray casting (nearest hit of body primitives, floor and wall) with a
// Kinect v1-like sensor model: axial noise growing with z^2, disparity quantisation, no reading
// at grazing angles, at silhouette edges and in the projector's shadow, and random dropouts.
// A frame depends only on (scene, parameters, seed, frame index): rendering it alone, in a
// sequence or on any number of threads gives the same bits.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "segue/capture/DepthFrame.h"
#include "segue/synth/BodyModel.h"
#include "segue/synth/RayCasting.h"
#include "segue/util/Status.h"

namespace segue {

struct DepthNoiseParameters {
  bool enabled = true;  // false: exact depth rounded to mm; only out-of-range pixels are empty
  double minRangeMetres = 0.5;
  double maxRangeMetres = 6.0;
  // Axial noise sigma = k z^2 (Khoshelham & Elberink 2012 measure ~1.5 mm at 1 m and ~2.4 cm
  // at 4 m for the Kinect v1).
  double axialNoisePerMetre = 0.0015;
  // Share of the noise variance that is spatially smooth (the sensor matches 9x9 windows, so
  // neighbouring pixels err together) and the grid spacing of that smooth part.
  double correlatedFraction = 0.6;
  double correlationPixels = 4.0;
  // The Kinect v1 reports 11-bit disparities: depth comes in steps uniform in 1/z, of
  // 0.0030711 /m (OpenNI's raw-to-metres constant), i.e. 3 mm at 1 m and 4.9 cm at 4 m.
  bool disparityQuantisation = true;
  double inverseDepthStep = 0.0030711016;
  double maxIncidenceDegrees = 78.0;  // steeper surfaces (normal vs ray) give no reading
  double edgeJumpMetres = 0.05;       // a neighbour differing this much marks a silhouette edge
  int edgeBandPixels = 1;             // neighbourhood radius that counts as "next to an edge"
  double edgeDropProbability = 0.5;   // chance that an edge pixel has no reading
  // IR projector offset along +x from the camera: surfaces it cannot light (left of nearer
  // objects in the image) give no reading. 0 turns shadows off.
  double projectorBaselineMetres = 0.075;
  double dropoutProbability = 0.001;  // isolated missing pixels anywhere
  Status validate() const;

  // The model's noise sigma at depth z, metres.
  double sigmaAt(double z) const { return axialNoisePerMetre * z * z; }
  // Depth after quantisation to the disparity grid (z itself when quantisation is off).
  double quantise(double z) const {
    if (!disparityQuantisation || z <= 0.0) return z;
    const double steps = std::floor(1.0 / (z * inverseDepthStep) + 0.5);
    return steps > 0.0 ? 1.0 / (steps * inverseDepthStep) : z;
  }
};

// What a render sees: body primitives, planes, then solids that are not the person (occluders);
// pixel surface labels index this order.
struct RenderScene {
  std::span<const BodyPrimitive> body;
  std::span<const Plane> planes;
  std::span<const Solid> solids{};
  static constexpr int kMaxPrimitives = 256;
  Status validate() const;
};

// Buffers reused from frame to frame. After a render they also hold what was hit, for tests
// and for tools that need the exact scene (person mask, true depth).
class RenderWorkspace {
 public:
  static constexpr std::int16_t kNoSurface = -1;

  // Per pixel, row-major: the label of the nearest surface (kNoSurface when the ray hit nothing
  // in range), its exact depth in metres (0 when none), and the cosine between its normal and
  // the ray.
  std::span<const std::int16_t> surfaces() const { return surfaces_; }
  std::span<const float> exactDepth() const { return exactDepth_; }
  std::span<const float> incidenceCosine() const { return incidence_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  friend void renderDepth(const Intrinsics&, const RenderScene&, const DepthNoiseParameters&,
                          std::uint64_t, std::int64_t, RenderWorkspace&, DepthFrame&);
  void resize(int width, int height);

  int width_ = 0;
  int height_ = 0;
  std::vector<std::int16_t> surfaces_;
  std::vector<float> exactDepth_;
  std::vector<float> incidence_;
  std::vector<std::array<int, 4>> primitiveBoxes_;  // u0, u1, v0, v1 per body primitive
  std::vector<float> smoothField_;                  // grid of the correlated noise
  std::vector<float> inverseDepth_;                 // 1 / exact depth, for the shadow test
};

// Renders frame `frame` into `out` (resized to the intrinsics). The scene must be valid
// (asserted); parameters are validated by their owners (SynthSpec).
void renderDepth(const Intrinsics& intrinsics, const RenderScene& scene,
                 const DepthNoiseParameters& noise, std::uint64_t seed, std::int64_t frame,
                 RenderWorkspace& workspace, DepthFrame& out);

}  // namespace segue
