#pragma once
// The transition preview's background work, apart from its widgets: the clips of the session
// (rebuilt, debounced, when the session or its re-estimation changes), one played preview, and
// the sweep of the bounce over every trigger time, each on a worker (JobSlot) where a newer
// request cancels the older. Results arrive as signals on the GUI thread, only while they
// still belong to the current clips.

#include <QObject>
#include <QTimer>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "runtime/JobSlot.h"
#include "transition/TransitionPreview.h"

namespace segue::app {

class ReestimationController;
class SessionController;

class PreviewJobs : public QObject {
  Q_OBJECT

 public:
  // The clips are the session's captures, each with its re-estimated track when it has one
  // (read when the clips are rebuilt).
  PreviewJobs(const SessionController& session, const ReestimationController& reestimation,
              QObject* parent = nullptr);

  // The clips: rebuilt 150 ms after the last call (re-estimation updates come in bursts).
  void scheduleLibrary(ClipFrames frames);
  // Forgets the clips, and stops what works on them (another session was opened).
  void dropLibrary();
  const std::shared_ptr<const PreviewLibrary>& library() const { return library_; }
  bool libraryPending() const { return debounce_.isActive() || libraryJob_.running(); }

  // One preview of the current clips; previewReady() brings it unless newer clips came first.
  void requestPreview(PreviewRequest request, int targetClip);

  // The bounce of `method` over trigger times 0, 0.05, ..., 1 for one clip pair and T. Asking
  // again for the pair being swept (or swept) starts nothing.
  struct SweepKey {
    int source = -1;
    int target = -1;
    TransitionMethod method = TransitionMethod::Policy;
    double threshold = 0.0;
    bool operator==(const SweepKey&) const = default;
  };
  // True when a new sweep started (false: the same key as the current one).
  bool requestSweep(const SweepKey& key);
  const std::vector<ArtifactMetrics>& sweep() const { return sweep_; }
  const std::vector<double>& sweepFractions() const { return sweepFractions_; }
  void forgetSweep() { sweepKey_.reset(); }

  JobSlot& libraryJob() { return libraryJob_; }
  JobSlot& previewJob() { return previewJob_; }
  JobSlot& sweepJob() { return sweepJob_; }
  bool settled() const;

 signals:
  void libraryReady();
  void previewReady(std::shared_ptr<Result<PlayedPreview>> played, int targetClip);
  void sweepReady();

 private:
  std::function<std::vector<PreviewCaptureInput>()> inputs_;
  ClipFrames frames_ = ClipFrames::Repetition;
  QTimer debounce_;
  JobSlot libraryJob_{QStringLiteral("transition clips")};
  JobSlot previewJob_{QStringLiteral("transition preview")};
  JobSlot sweepJob_{QStringLiteral("trigger sweep")};
  std::shared_ptr<const PreviewLibrary> library_;
  std::optional<SweepKey> sweepKey_;  // what sweep_ (or the running sweep) is of
  std::vector<ArtifactMetrics> sweep_;
  std::vector<double> sweepFractions_;
};

}  // namespace segue::app
