#pragma once
// Trigger scripts: a JSON list of events [{"time": 1.2, "clip": "hurray"}, ...] standing for the
// user motions a sensor recognises. Playing one from a start clip gives the animation the
// viewer would see and the metrics of every transition in it. Deterministic: the same script,
// clips and options give bit-identical results.

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/animation/Animator.h"
#include "segue/animation/Bvh.h"
#include "segue/animation/ClipSimilarity.h"
#include "segue/animation/TransitionMetrics.h"
#include "segue/animation/TransitionPolicy.h"
#include "segue/util/Status.h"

namespace segue {

struct TriggerEvent {
  double time = 0.0;  // s from the start of the playback
  std::string clip;
  double clipTime = 0.0;  // clip time the target enters at ("clipTime" in JSON; default 0)
};

// Parses the JSON text of a script; errors name the file, the line (syntax) or the event.
Result<std::vector<TriggerEvent>> parseTriggerScript(std::string_view json,
                                                     const std::string& fileName = "script");
Result<std::vector<TriggerEvent>> readTriggerScript(const std::filesystem::path& file);
// Times finite, >= 0 and strictly increasing; every clip in the library.
Status validateTriggerEvents(std::span<const TriggerEvent> events, const ClipLibrary& library,
                             const std::string& fileName = "script");

struct ScriptOptions {
  std::string startClip;  // plays from t = 0
  TransitionMethod method = TransitionMethod::Policy;
  TransitionParameters transition;
  AnimatorOptions animator;
  ArtifactParameters artifacts;
  double sampleRate = 0.0;  // frames per second of the output; 0: the start clip's rate
  // Length of the output; <= 0: until the last triggered clip has played through.
  double duration = 0.0;
  Status validate() const;
};

struct ScriptTransition {
  TransitionDecision decision;
  ArtifactMetrics metrics;
};

struct ScriptResult {
  double sampleRate = 30.0;
  std::vector<double> times;
  std::vector<LocalPose> poses;               // on the library's rig (positions solved back in
                                              // PoseSpace::Positions)
  std::vector<Eigen::Vector3f> positions;     // frames x joints, as sampled in the pose space
  std::vector<float> clipWeights;             // frames x clips: normalised weight of each clip
  std::vector<ScriptTransition> transitions;  // one per event
  std::int64_t frameCount() const { return static_cast<std::int64_t>(times.size()); }
};

// How long a transition lasts after its trigger (fade, source fade-out, spline span or the
// inertialization's counted half-lives).
double transitionLength(const TransitionDecision& decision, const TransitionParameters& transition,
                        const ArtifactParameters& artifacts);

// Planted flags (samples x feet) for a window of samples at `times` around a transition.
std::vector<std::uint8_t> plantedFlags(const ClipLibrary& library, const FootContact& feet,
                                       const TransitionDecision& decision,
                                       std::span<const double> times);

Result<ScriptResult> runTriggerScript(std::shared_ptr<const ClipLibrary> library,
                                      std::shared_ptr<const ClipSimilarity> similarity,
                                      std::span<const TriggerEvent> events,
                                      const ScriptOptions& options);

// CSV: time, then x y z of every joint (optical frame, metres), then each clip's weight.
std::string formatAnimationCsv(const ScriptResult& result, const ClipLibrary& library);
// JSON: the options, the clips, and per transition its decision and metrics.
std::string formatTransitionMetricsJson(const ScriptResult& result, const ClipLibrary& library,
                                        const ScriptOptions& options);

// The files of a played script: BVH (required), CSV and metrics JSON (empty path: not
// written). Every file is formatted and written beside its target first, then all are renamed:
// a failure leaves the previous files as they were.
struct ScriptOutputs {
  std::filesystem::path bvh;
  std::filesystem::path csv;
  std::filesystem::path metrics;
  BvhWriteOptions bvhOptions;
};
Status writeScriptOutputs(const ScriptResult& result, const ClipLibrary& library,
                          const ScriptOptions& options, const ScriptOutputs& outputs);

}  // namespace segue
