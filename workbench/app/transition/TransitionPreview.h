#pragma once
// What the transition preview plays, without widgets: the session's captures as clips on one
// rig, and one preview = a source clip with timed triggers (the slider's, a motion-graph edge,
// keys 1-9) played by core's engine. The animation and its metrics are runTriggerScript's; the
// pose at any time is the same commands' Animator, so scrubbing needs no frame grid.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "segue/animation/Animator.h"
#include "segue/animation/ClipSimilarity.h"
#include "segue/animation/TransitionScript.h"
#include "segue/capture/Capture.h"
#include "segue/util/Progress.h"

namespace segue::app {

// Which frames of a capture make its clip.
enum class ClipFrames : std::uint8_t {
  Repetition,  // the first repetition (between its first two "repetition" markers): a gesture
  Whole,       // every frame (motion-graph edges address whole captures)
};

struct PreviewCaptureInput {
  std::shared_ptr<const Capture> capture;
  // The track to play: the re-estimated one when there is one (may be null).
  std::shared_ptr<const SkeletonTrack> reestimated;
};

// The session's captures as clips. Captures without a skeleton are left out.
struct PreviewLibrary {
  std::shared_ptr<const ClipLibrary> library;
  std::shared_ptr<const ClipSimilarity> similarity;
  ClipFrames frames = ClipFrames::Repetition;
  std::vector<int> captureOfClip;        // session capture index per clip
  std::vector<std::int64_t> firstFrame;  // capture frame of the clip's frame 0
  std::vector<std::string> trackOfClip;  // "re-estimated", "sensor", ...
  // The track each clip was made from (for the person's clouds, bound to it).
  std::vector<std::shared_ptr<const SkeletonTrack>> trackPtrOfClip;
  Status status;  // why there is no library
  // The clip of a capture, if it has one.
  std::optional<int> clipOfCapture(int capture) const;
};

// Builds the clips (re-estimated track when present, else the sensor's, else any) and their
// similarity. Runs on a worker.
PreviewLibrary buildPreviewLibrary(const std::vector<PreviewCaptureInput>& captures,
                                   ClipFrames frames, const ProgressReporter& progress = {});

// Per-frame curves of a played animation, for plotting under the view. Their maxima (and sum)
// over a transition's window are the engine's metrics of that window: speed jump -> bounce,
// squared jerk -> jerk energy (sum x sample period, mean over joints), bone error -> bone-length
// error.
struct PreviewCurves {
  std::vector<double> speedJump;    // m/s: largest change of a joint's velocity at this sample
  std::vector<double> squaredJerk;  // m^2/s^6: mean over joints of |third difference|^2
  std::vector<double> boneError;    // m: largest |bone length - rest length|
};
PreviewCurves previewCurves(const ScriptResult& result, const Rig& rig);

// One preview: the source clip from t = 0 and its triggers, with the engine's settings.
struct PreviewRequest {
  int sourceClip = 0;
  std::vector<TriggerEvent> triggers;  // strictly increasing times, clip names of the library
  TransitionMethod method = TransitionMethod::Policy;
  TransitionParameters transition;
};

struct PlayedPreview {
  PreviewRequest request;
  ScriptResult result;                       // frames, poses and per-trigger decisions and metrics
  std::shared_ptr<const Animator> animator;  // the same commands, for poses at any time
  PreviewCurves curves;
  double duration() const { return result.times.empty() ? 0.0 : result.times.back(); }
};

Result<PlayedPreview> playPreview(const PreviewLibrary& library, const PreviewRequest& request);

// Trigger times s (normalised source time) of a sweep, 0, 1/(steps-1), ..., 1.
std::vector<double> sweepFractions(int steps);

// Metrics of the single transition source -> target triggered at each s of `fractions`.
// Cancellable; runs on a worker.
Result<std::vector<ArtifactMetrics>> sweepTrigger(const PreviewLibrary& library, int sourceClip,
                                                  int targetClip, TransitionMethod method,
                                                  const TransitionParameters& transition,
                                                  const std::vector<double>& fractions,
                                                  const ProgressReporter& progress = {});

}  // namespace segue::app
