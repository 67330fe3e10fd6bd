#include "transition/PreviewJobs.h"

#include "capture/ReestimationController.h"
#include "session/SessionController.h"

namespace segue::app {
namespace {

constexpr int kSweepSteps = 21;  // s = 0, 0.05, ..., 1, as the transition lab samples it

}  // namespace

PreviewJobs::PreviewJobs(const SessionController& session,
                         const ReestimationController& reestimation, QObject* parent)
    : QObject(parent), inputs_([&session, &reestimation] {
        std::vector<PreviewCaptureInput> inputs;
        for (int k = 0; k < session.captureCount(); ++k)
          inputs.push_back({session.capture(k), reestimation.track(k)});
        return inputs;
      }) {
  debounce_.setSingleShot(true);
  debounce_.setInterval(150);
  connect(&debounce_, &QTimer::timeout, this, [this] {
    libraryJob_.start([this, inputs = inputs_(), frames = frames_](
                          const ProgressReporter& progress) -> std::function<void()> {
      auto built =
          std::make_shared<const PreviewLibrary>(buildPreviewLibrary(inputs, frames, progress));
      if (built->status.code() == StatusCode::Cancelled) return {};
      return [this, built] {
        library_ = built;
        sweepKey_.reset();
        emit libraryReady();
      };
    });
  });
}

void PreviewJobs::scheduleLibrary(ClipFrames frames) {
  frames_ = frames;
  debounce_.start();
}

void PreviewJobs::dropLibrary() {
  libraryJob_.cancel();
  previewJob_.cancel();
  sweepJob_.cancel();
  library_.reset();
  sweepKey_.reset();
  sweep_.clear();
}

void PreviewJobs::requestPreview(PreviewRequest request, int targetClip) {
  if (!library_ || !library_->library) return;
  // A few hundred poses and their metrics: tens of milliseconds optimised, more in a debug
  // build, so on a worker; a newer request cancels this one, playback goes on meanwhile.
  previewJob_.start([this, library = library_, request = std::move(request),
                     targetClip](const ProgressReporter& progress) -> std::function<void()> {
    auto played = playPreview(*library, request);
    if (progress.cancelled()) return {};
    auto shared = std::make_shared<Result<PlayedPreview>>(std::move(played));
    return [this, library, shared, targetClip] {
      if (library != library_) return;  // the clips changed meanwhile
      emit previewReady(shared, targetClip);
    };
  });
}

bool PreviewJobs::requestSweep(const SweepKey& key) {
  if (!library_ || !library_->library) return false;
  if (sweepKey_ && *sweepKey_ == key) return false;
  sweepKey_ = key;
  sweep_.clear();
  sweepFractions_ = app::sweepFractions(kSweepSteps);
  TransitionParameters transition;
  transition.threshold = key.threshold;
  sweepJob_.start([this, library = library_, key, transition, fractions = sweepFractions_](
                      const ProgressReporter& progress) -> std::function<void()> {
    auto swept =
        sweepTrigger(*library, key.source, key.target, key.method, transition, fractions, progress);
    if (!swept) return {};
    return [this, metrics = std::move(swept).value()] {
      sweep_ = metrics;
      emit sweepReady();
    };
  });
  return true;
}

bool PreviewJobs::settled() const {
  return !debounce_.isActive() && !libraryJob_.running() && !previewJob_.running() &&
         !sweepJob_.running();
}

}  // namespace segue::app
