#pragma once
// The animation engine: clips playing as weighted layers, in the spirit of Unity's legacy
// Animation component (play, crossFade, blend), plus two switches that smooth the seam
// (a five-knot spline and inertialization).
//
// The Animator is a timeline: every command carries the time it happens, commands come in time
// order, and the pose at any time is a pure function of the commands issued so far. Sampling is
// const, deterministic and allocation-free with a caller-owned AnimatorScratch, so a GUI can
// scrub freely and worker threads can sample one Animator at once (docs/animation.md).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "segue/animation/Clip.h"
#include "segue/skeleton/Rig.h"
#include "segue/util/Status.h"

namespace segue {

// How layers are mixed.
enum class PoseSpace : std::uint8_t {
  LocalRotations,  // quaternions per joint + root translation on the rig: bones keep their length
  Positions,       // joint positions averaged: bones shorten (offered for comparison)
};
const char* toString(PoseSpace space);

enum class RotationBlend : std::uint8_t {
  Nlerp,  // normalised weighted sum of hemisphere-aligned quaternions (order-independent)
  Slerp,  // successive slerps (exact for two layers)
};

struct AnimatorOptions {
  PoseSpace poseSpace = PoseSpace::LocalRotations;
  RotationBlend rotationBlend = RotationBlend::Nlerp;
  // Layers that may hold weight at once; beyond it the lightest layer is dropped.
  int maxLayers = 16;
  // Step of the finite differences that measure velocities at a switch (inertialization).
  double velocityStep = 1.0 / 120.0;
  Status validate() const;
};

// Whether a command starts the clip anew or adjusts a playing instance of it.
enum class ClipStart : std::uint8_t {
  Restart,   // a new instance from clip time 0 (the paper: the target animation starts)
  Continue,  // the most recent instance still holding weight, if any (Unity's behaviour)
};

struct PlayOptions {
  double speed = 1.0;            // clip seconds per second, positive
  std::optional<WrapMode> wrap;  // default: the clip's
  ClipStart start = ClipStart::Restart;
  // Clip time a new instance enters at, in [0, clip length] (a motion-graph edge enters its
  // target mid-clip); ignored when an instance continues.
  double clipTime = 0.0;
};

// One playing clip at one time, as sampling sees it (Unity's AnimationState).
struct LayerState {
  int instance = -1;
  int clip = -1;
  double clipTime = 0.0;  // after the wrap mode
  double speed = 1.0;
  WrapMode wrap = WrapMode::Clamp;
  float weight = 0.0F;            // as set by the commands
  float targetWeight = 0.0F;      // where the current fade is heading
  float normalizedWeight = 0.0F;  // weight / sum of weights: what the pose is made of
};

// Scratch buffers for sampling: make one per thread with Animator::makeScratch().
struct AnimatorScratch {
  std::vector<LocalPose> layers;
  std::vector<float> weights;
  std::vector<int> instances;
  std::vector<Eigen::Quaternionf> globals;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> splineKnots;  // spline correction: knot roots
  std::vector<Eigen::Quaternionf> splineRotations;
  LocalPose target;
  LocalPose spline;
};

class Animator {
 public:
  // Options from a user (a file, a command line, a control) go through create(), which refuses
  // a missing library or bad options; the constructor takes them as valid (asserts only).
  static Result<Animator> create(std::shared_ptr<const ClipLibrary> library,
                                 AnimatorOptions options = {});
  explicit Animator(std::shared_ptr<const ClipLibrary> library, AnimatorOptions options = {});

  const ClipLibrary& library() const { return *library_; }
  const std::shared_ptr<const ClipLibrary>& libraryPtr() const { return library_; }
  const AnimatorOptions& options() const { return options_; }
  const Rig& rig() const { return library_->rig(); }

  // --- commands. `time` must not precede the previous command's; a refused command changes
  // nothing.
  // Starts `clip` at full weight and stops every other layer at once.
  Status play(double time, int clip, const PlayOptions& options = {});
  // Fades `clip` in to weight 1 and every other layer out to 0, both over `fadeLength` s.
  Status crossFade(double time, int clip, double fadeLength, const PlayOptions& options = {});
  // Fades `clip` to `targetWeight` (in [0, 1]) over `fadeLength` s; other layers keep theirs.
  Status blend(double time, int clip, double targetWeight, double fadeLength,
               const PlayOptions& options = {});
  // Fades every instance of `clip` out to 0 over `fadeLength` s.
  Status fadeOut(double time, int clip, double fadeLength);
  // Fades one instance (LayerState::instance) to `targetWeight` over `fadeLength` s.
  Status fadeInstance(double time, int instance, double targetWeight, double fadeLength);
  // Switches to `clip` at once and hides the jump: the offset between the previous pose and
  // the new one (rotation and root, with their velocities) decays to zero with a critically
  // damped spring whose half-life is `halfLife` s. Needs PoseSpace::LocalRotations.
  Status inertialize(double time, int clip, double halfLife, const PlayOptions& options = {});
  // Switches to `clip` and replaces the seam by a Catmull-Rom spline through five knots
  // `knotSpacing` s apart (the motion-graph paper §3.3, live: the knots start at the switch): two
  // of the previous motion, one halfway between both, two of the new clip. Needs LocalRotations.
  Status splineSwitch(double time, int clip, double knotSpacing, const PlayOptions& options = {});

  // --- queries
  double lastCommandTime() const { return lastCommandTime_; }
  AnimatorScratch makeScratch() const;
  // The pose at `time` (layers blended as local rotations, corrections applied). When no
  // layer holds weight it is where the last layer left it; before the first command, the first
  // clip's first frame; with no command at all, the rest pose at the origin. In
  // PoseSpace::Positions this is the rotation-space blend; use samplePositions.
  void sample(double time, LocalPose& out, AnimatorScratch& scratch) const;
  // Joint positions at `time` in the animator's pose space.
  void samplePositions(double time, std::span<Eigen::Vector3f> out, AnimatorScratch& scratch) const;
  // The layers holding weight at `time`, heaviest first; returns how many were written (at most
  // out.size()). Allocates nothing.
  int layers(double time, std::span<LayerState> out) const;
  // The heaviest layer at `time` (the "source" of a transition), if any holds weight.
  std::optional<LayerState> dominantLayer(double time) const;
  // Instances ever started (for layers(): LayerState::instance indexes this).
  int instanceCount() const { return static_cast<int>(instances_.size()); }

 private:
  struct WeightKey {
    double time;
    float weight;
  };
  struct Instance {
    int clip = -1;
    double startTime = 0.0;
    double startClipTime = 0.0;  // clip time at startTime
    double speed = 1.0;
    WrapMode wrap = WrapMode::Clamp;
    double stopTime = std::numeric_limits<double>::infinity();
    // From here on the weight stays zero (stopped, or faded out for good).
    double silentFrom = std::numeric_limits<double>::infinity();
    std::vector<WeightKey> keys;
    float weightAt(double time) const;
    void refresh();
    double clipTime(double time, const Clip& source) const;
  };
  enum class CorrectionKind : std::uint8_t { Inertialization, Spline };
  struct Correction {
    CorrectionKind kind = CorrectionKind::Inertialization;
    double startTime = 0.0;
    double endTime = 0.0;
    int targetInstance = -1;
    double parameter = 0.0;  // half-life or knot spacing
    // Inertialization: rotation offsets (rotation vectors) then root offset; and velocities.
    std::vector<Eigen::Vector3f> offset;
    std::vector<Eigen::Vector3f> velocity;
    // Spline: 7 knots (one before, five, one after), poses.
    std::vector<LocalPose> knots;
  };

  Status checkCommand(double time, int clip, const PlayOptions& options) const;
  Status checkFade(double fadeLength) const;
  // Starts or finds the instance a command targets; returns its index.
  int targetInstance(double time, int clip, const PlayOptions& options);
  void setFade(Instance& instance, double time, float target, double fadeLength) const;
  void enforceLayerLimit(double time, int keep);
  void stopOthers(double time, int keep);
  int holdInstance(double time) const;
  void endCorrections(double time);
  void sampleBase(double time, LocalPose& out, AnimatorScratch& scratch) const;
  int gatherLayers(double time, AnimatorScratch& scratch) const;
  void applyCorrections(double time, LocalPose& pose, AnimatorScratch& scratch) const;
  void sampleInstance(int instance, double time, LocalPose& out) const;

  std::shared_ptr<const ClipLibrary> library_;
  AnimatorOptions options_;
  std::vector<Instance> instances_;
  std::vector<Correction> corrections_;
  double lastCommandTime_ = -std::numeric_limits<double>::infinity();
};

// --- small pieces of the engine that tests and the lab use directly.

// Rotation vector (axis * angle, |angle| <= pi) of a unit quaternion, and back.
Eigen::Vector3f rotationVector(const Eigen::Quaternionf& q);
Eigen::Quaternionf fromRotationVector(const Eigen::Vector3f& v);

// Critically damped decay of an offset x0 with velocity v0 after `elapsed` seconds. The
// half-life is where the offset has halved when it started at rest (v0 = 0).
Eigen::Vector3f decayOffset(const Eigen::Vector3f& x0, const Eigen::Vector3f& v0, double halfLife,
                            double elapsed);

}  // namespace segue
