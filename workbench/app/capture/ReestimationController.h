#pragma once
// Runs exemplar re-estimation over the open session in the background and keeps the result:
// automatically when a session opens, and again (re-estimation only, the person clouds are
// kept) when the fit threshold changes. Views ask it for a capture's re-estimated track and a
// frame's status.

#include <QObject>
#include <QString>
#include <QTimer>

#include <memory>

#include "capture/ReestimationJob.h"
#include "runtime/JobSlot.h"
#include "session/PipelineParameters.h"
#include "session/SessionController.h"

namespace segue::app {

class ReestimationController : public QObject {
  Q_OBJECT

 public:
  ReestimationController(SessionController& session, PipelineParameters& parameters,
                         QObject* parent = nullptr);

  JobSlot& job() { return job_; }
  bool settled() const { return !job_.running() && !debounce_.isActive(); }
  // The last completed run (null before the first), and its problem when it failed.
  const std::shared_ptr<const ReestimationOutcome>& outcome() const { return outcome_; }
  std::shared_ptr<const CaptureReestimation> capture(int index) const;
  // The re-estimated track of a capture, sharing the result's lifetime.
  std::shared_ptr<const SkeletonTrack> track(int index) const;
  // A capture's segmented person clouds once segmentation has run (null before, or without depth).
  std::shared_ptr<const PersonCloudSequence> personClouds(int index) const;
  // Short rich text for a view's caption ("valid · 0.062 m", "re-estimated · 0.140 → 0.071 m")
  // and the long form for its tooltip (the exemplar frame, the reason for a rejection).
  QString frameNote(FrameRef ref) const;
  QString frameDetail(FrameRef ref) const;
  double threshold() const;

  void scheduleRun();

 signals:
  void updated();

 private:
  void run();

  SessionController& session_;
  PipelineParameters& parameters_;
  std::shared_ptr<const PersonClouds> clouds_;  // of the open session's captures
  std::shared_ptr<const ReestimationOutcome> outcome_;
  QTimer debounce_;
  JobSlot job_{QStringLiteral("re-estimation")};
};

// A frame's status as rich text: its name on its colour of the frame-state palette.
QString frameStatusBadge(FrameStatus status);

}  // namespace segue::app
