#pragma once
// The clips the animation commands (transition, transition-lab) play: one clip per capture of
// the inputs (captures or sessions), named after the capture, all solved onto one rig.
// A clip is one repetition of the capture's motion by default (the captures' "repetition"
// markers), which is what the transition paper calls an animation; --clip-frames whole takes it
// all.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "CaptureInputs.h"
#include "TrackSelection.h"
#include "segue/animation/Clip.h"
#include "segue/animation/TransitionPolicy.h"
#include "segue/session/ParameterKeys.h"

namespace segue::cli {

struct ClipInputOptions {
  std::vector<std::string> inputs;
  std::string track;                      // role or name; empty: reestimated, truth, sensor
  std::string clipFrames = "repetition";  // or "whole"
  int repetition = 0;
  std::string wrap = "clamp";
};

inline void addClipInputOptions(CLI::App& app, ClipInputOptions& options) {
  app.add_option("inputs", options.inputs, "Captures or sessions whose captures are the clips")
      ->required();
  app.add_option("--track", options.track,
                 "Skeleton track by role (reestimated, truth, sensor, derived) or name; default: "
                 "reestimated, else truth, else sensor");
  app.add_option("--clip-frames", options.clipFrames,
                 "repetition: one repetition of each capture (between its 'repetition' markers); "
                 "whole: every frame")
      ->check(CLI::IsMember({"repetition", "whole"}));
  app.add_option("--repetition", options.repetition, "Which repetition (0-based)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--wrap", options.wrap, "What a clip does past its end: once, loop, clamp")
      ->check(CLI::IsMember({"once", "loop", "clamp"}));
}

// Animations prefer the re-estimated track, then the ground truth, then the sensor's.
inline Result<const SkeletonTrack*> animationTrack(const Capture& capture,
                                                   const std::string& selector) {
  return chooseTrack(capture, selector,
                     {TrackRole::Reestimated, TrackRole::GroundTruth, TrackRole::Sensor});
}

// Builds the library; `notes` receives what the user should know (a capture without markers
// played whole), `sessionParameters` (when given) the parameters of the first session.
inline Result<std::shared_ptr<const ClipLibrary>> buildClipLibrary(
    const ClipInputOptions& options, const ProgressReporter& progress,
    std::vector<std::string>& notes, std::optional<ParameterSet>* sessionParameters = nullptr) {
  auto loaded = loadCaptureInputs(options.inputs, progress, sessionParameters);
  if (!loaded) return loaded.status();
  const WrapMode wrap = wrapModeFromString(options.wrap).value_or(WrapMode::Clamp);
  std::vector<ClipSource> sources;
  for (const LoadedCapture& entry : *loaded) {
    const Capture& capture = *entry.capture;
    auto track = animationTrack(capture, options.track);
    if (!track) return track.status();
    ClipSource source{.name = capture.name(), .track = *track, .fps = capture.fps(), .wrap = wrap};
    if (options.clipFrames == "repetition") {
      std::vector<std::int64_t> starts;
      for (const FrameMarker& marker : capture.markers()) {
        if (marker.label == "repetition") starts.push_back(marker.frame);
      }
      std::sort(starts.begin(), starts.end());
      const auto k = static_cast<std::size_t>(options.repetition);
      if (k < starts.size()) {
        source.firstFrame = starts[k];
        source.lastFrame = k + 1 < starts.size() ? starts[k + 1] - 1 : (*track)->frameCount() - 1;
      } else {
        notes.push_back("capture '" + capture.name() + "' has " + std::to_string(starts.size()) +
                        " repetition markers: using all its frames");
      }
    }
    sources.push_back(source);
  }
  auto library = ClipLibrary::build(sources);
  if (!library) return library.status();
  return std::make_shared<const ClipLibrary>(std::move(library).value());
}

// A session's policy.threshold where the command line gave no --threshold.
inline void applySessionPolicy(const std::optional<ParameterSet>& sessionParameters,
                               const CLI::App& app, TransitionParameters& p) {
  if (sessionParameters && app.count("--threshold") == 0) {
    p.threshold = sessionParameters->getDouble(parameter_keys::kPolicyThreshold, p.threshold);
  }
}

// The transition constants every animation command exposes.
inline void addTransitionOptions(CLI::App& app, TransitionParameters& p, bool& unitySourceEnd) {
  app.add_option("--threshold", p.threshold,
                 "T: cross-fade when s > T, else blend (paper: 0.6); default: the session's "
                 "policy.threshold, else 0.6");
  app.add_option("--min-fade", p.minimumFadeLength, "Shortest fade, s");
  app.add_option("--fixed-fade", p.fixedFadeLength,
                 "Fade length in s instead of target length x (1 - s); negative: the rule");
  app.add_flag("--unity-source-end", unitySourceEnd,
               "Blend: let the source stop at its end (Unity) instead of fading it out over its "
               "remaining time");
  app.add_option("--min-weight", p.minimumBlendWeight, "Smallest blend weight");
  app.add_option("--max-weight", p.maximumBlendWeight, "Largest blend weight");
  app.add_option("--knot-spacing", p.splineKnotSpacing, "Spline knot spacing, s");
  app.add_option("--half-life", p.inertializationHalfLife, "Inertialization half-life, s");
}

}  // namespace segue::cli
