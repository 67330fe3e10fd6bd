#include "transition/TransitionPreview.h"

#include <algorithm>
#include <cmath>

namespace segue::app {

std::optional<int> PreviewLibrary::clipOfCapture(int capture) const {
  for (std::size_t c = 0; c < captureOfClip.size(); ++c) {
    if (captureOfClip[c] == capture) return static_cast<int>(c);
  }
  return std::nullopt;
}

PreviewLibrary buildPreviewLibrary(const std::vector<PreviewCaptureInput>& captures,
                                   ClipFrames frames, const ProgressReporter& progress) {
  PreviewLibrary out;
  out.frames = frames;
  std::vector<ClipSource> sources;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < captures.size(); ++k) {
    const PreviewCaptureInput& input = captures[k];
    if (!input.capture) continue;
    const Capture& capture = *input.capture;
    // Rejected frames of a re-estimated track are untracked: a track mostly rejected has too
    // little to play, and the sensor's is shown instead.
    const SkeletonTrack* track = input.reestimated.get();
    std::shared_ptr<const SkeletonTrack> shared = input.reestimated;
    if (track != nullptr) {
      const TrackingStatistics counts = track->statistics();
      const std::int64_t samples = counts.tracked + counts.inferred + counts.notTracked;
      if (samples == 0 || 2 * (counts.tracked + counts.inferred) < samples) track = nullptr;
    }
    std::string role = "re-estimated";
    for (TrackRole fallback : {TrackRole::Sensor, TrackRole::GroundTruth}) {
      if (track != nullptr) break;
      track = capture.track(fallback);
      role = toString(fallback);
    }
    if (track == nullptr && !capture.tracks().empty()) {
      track = &capture.tracks().front();
      role = track->name();
    }
    if (track != input.reestimated.get()) {
      // A track of the capture: shared for as long as the capture is.
      shared = std::shared_ptr<const SkeletonTrack>(input.capture, track);
    }
    if (track == nullptr || track->frameCount() < 2) continue;
    // Clip names are unique in a library; captures of one name get their number.
    std::string name = capture.name();
    if (std::find(names.begin(), names.end(), name) != names.end())
      name += " #" + std::to_string(k + 1);
    names.push_back(name);
    ClipSource source{.name = name, .track = track, .fps = capture.fps()};
    if (frames == ClipFrames::Repetition) {
      std::vector<std::int64_t> starts;
      for (const FrameMarker& marker : capture.markers()) {
        if (marker.label == "repetition") starts.push_back(marker.frame);
      }
      std::sort(starts.begin(), starts.end());
      if (starts.size() >= 2 && starts[1] - starts[0] >= 2) {
        source.firstFrame = starts[0];
        source.lastFrame = starts[1] - 1;
      }
    }
    sources.push_back(source);
    out.captureOfClip.push_back(static_cast<int>(k));
    out.firstFrame.push_back(source.firstFrame);
    out.trackOfClip.push_back(role);
    out.trackPtrOfClip.push_back(std::move(shared));
  }
  if (progress.cancelled()) {
    out.status = Status(StatusCode::Cancelled, "cancelled");
    return out;
  }
  if (sources.empty()) {
    out.status = Status(StatusCode::InvalidArgument, "no capture of the session has a skeleton");
    return out;
  }
  progress.report(0.2, "transition clips");
  auto library = ClipLibrary::build(sources);
  if (!library) {
    out.status = library.status();
    out.captureOfClip.clear();
    return out;
  }
  out.library = std::make_shared<const ClipLibrary>(std::move(library).value());
  progress.report(0.8, "clip similarity");
  auto similarity = ClipSimilarity::compute(*out.library);
  if (!similarity) {
    out.status = similarity.status();
    out.library.reset();
    out.captureOfClip.clear();
    return out;
  }
  out.similarity = std::make_shared<const ClipSimilarity>(std::move(similarity).value());
  return out;
}

PreviewCurves previewCurves(const ScriptResult& result, const Rig& rig) {
  PreviewCurves curves;
  const auto n = static_cast<std::size_t>(rig.jointCount());
  const auto samples = static_cast<std::size_t>(result.frameCount());
  curves.speedJump.assign(samples, 0.0);
  curves.squaredJerk.assign(samples, 0.0);
  curves.boneError.assign(samples, 0.0);
  const auto rate = static_cast<float>(result.sampleRate);
  const double rate3 = result.sampleRate * result.sampleRate * result.sampleRate;
  auto at = [&](std::size_t k, std::size_t j) -> const Eigen::Vector3f& {
    return result.positions[k * n + j];
  };
  // The same arithmetic as measureArtifacts, kept per sample (attributed to the latest sample
  // of each difference) so that a window's maximum or sum gives its metric.
  for (std::size_t k = 0; k < samples; ++k) {
    if (k >= 2) {
      for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Vector3f v0 = (at(k - 1, j) - at(k - 2, j)) * rate;
        const Eigen::Vector3f v1 = (at(k, j) - at(k - 1, j)) * rate;
        curves.speedJump[k] = std::max(curves.speedJump[k], static_cast<double>((v1 - v0).norm()));
      }
    }
    if (k >= 3) {
      double sum = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Vector3d d =
            (at(k, j) - 3.0F * at(k - 1, j) + 3.0F * at(k - 2, j) - at(k - 3, j)).cast<double>() *
            rate3;
        sum += d.squaredNorm();
      }
      curves.squaredJerk[k] = sum / static_cast<double>(n);
    }
    curves.boneError[k] = static_cast<double>(rig.maxBoneLengthError(
        std::span<const Eigen::Vector3f>(result.positions.data() + k * n, n)));
  }
  return curves;
}

Result<PlayedPreview> playPreview(const PreviewLibrary& library, const PreviewRequest& request) {
  if (!library.library) return Status(StatusCode::InvalidArgument, "no clips to play");
  const ClipLibrary& clips = *library.library;
  if (request.sourceClip < 0 || request.sourceClip >= clips.size()) {
    return Status(StatusCode::InvalidArgument,
                  "no source clip " + std::to_string(request.sourceClip));
  }
  ScriptOptions options;
  options.startClip = clips.clip(request.sourceClip).name();
  options.method = request.method;
  options.transition = request.transition;
  auto result = runTriggerScript(library.library, library.similarity, request.triggers, options);
  if (!result) return result.status();

  // The same commands on an animator of our own: runTriggerScript's issues them the same way.
  auto animator = std::make_shared<Animator>(library.library, options.animator);
  SEGUE_RETURN_IF_ERROR(animator->play(0.0, request.sourceClip));
  const TransitionPolicy policy(options.transition, library.similarity);
  for (const TriggerEvent& event : request.triggers) {
    auto decision = policy.trigger(*animator, event.time, *clips.find(event.clip), options.method,
                                   PlayOptions{.clipTime = event.clipTime});
    if (!decision) return decision.status();
  }
  PlayedPreview played;
  played.request = request;
  played.curves = previewCurves(*result, clips.rig());
  played.result = std::move(result).value();
  played.animator = std::move(animator);
  return played;
}

std::vector<double> sweepFractions(int steps) {
  std::vector<double> fractions;
  const int count = std::max(2, steps);
  for (int k = 0; k < count; ++k)
    fractions.push_back(static_cast<double>(k) / (count - 1));
  return fractions;
}

Result<std::vector<ArtifactMetrics>> sweepTrigger(const PreviewLibrary& library, int sourceClip,
                                                  int targetClip, TransitionMethod method,
                                                  const TransitionParameters& transition,
                                                  const std::vector<double>& fractions,
                                                  const ProgressReporter& progress) {
  if (!library.library) return Status(StatusCode::InvalidArgument, "no clips to play");
  const ClipLibrary& clips = *library.library;
  if (targetClip < 0 || targetClip >= clips.size() || sourceClip < 0 ||
      sourceClip >= clips.size()) {
    return Status(StatusCode::InvalidArgument,
                  "no clips " + std::to_string(sourceClip) + " -> " + std::to_string(targetClip));
  }
  const double sourceLength = clips.clip(sourceClip).length();
  std::vector<ArtifactMetrics> out;
  for (std::size_t k = 0; k < fractions.size(); ++k) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "trigger sweep cancelled");
    const std::vector<TriggerEvent> triggers{
        {fractions[k] * sourceLength, clips.clip(targetClip).name()}};
    ScriptOptions options;
    options.startClip = clips.clip(sourceClip).name();
    options.method = method;
    options.transition = transition;
    auto result = runTriggerScript(library.library, library.similarity, triggers, options);
    if (!result) return result.status();
    out.push_back(result->transitions.front().metrics);
    progress.report(static_cast<double>(k + 1) / static_cast<double>(fractions.size()),
                    "trigger sweep");
  }
  return out;
}

}  // namespace segue::app
