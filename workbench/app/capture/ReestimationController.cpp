#include "capture/ReestimationController.h"

#include <QColor>

#include <cmath>

#include "segue/render/Palette.h"

namespace segue::app {

QString frameStatusBadge(FrameStatus status) {
  // The state's colour from the frame-state palette as the badge's ground, with dark or light
  // text by its lightness (the exemplar's white would vanish as text on a light panel).
  const render::Rgb c = render::frameStateColour(status);
  const double luma = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
  return QStringLiteral(
             "<span style=\"background-color:%1; color:%2\">&nbsp;<b>%3</b>&nbsp;</span>")
      .arg(QColor(c.r, c.g, c.b).name(),
           luma > 140.0 ? QStringLiteral("#111111") : QStringLiteral("#ffffff"),
           QString::fromUtf8(toString(status)));
}

ReestimationController::ReestimationController(SessionController& session,
                                               PipelineParameters& parameters, QObject* parent)
    : QObject(parent), session_(session), parameters_(parameters) {
  debounce_.setSingleShot(true);
  debounce_.setInterval(300);
  connect(&debounce_, &QTimer::timeout, this, &ReestimationController::run);
  connect(&session_, &SessionController::sessionChanged, this, [this] {
    job_.cancel();
    clouds_.reset();
    outcome_.reset();
    emit updated();
    if (session_.captureCount() > 0) scheduleRun();
  });
  connect(&parameters_, &PipelineParameters::changed, this, [this](const QString& key) {
    if (key.startsWith(QStringLiteral("fit."))) scheduleRun();
  });
}

double ReestimationController::threshold() const {
  return parameters_.value(QStringLiteral("fit.threshold"));
}

void ReestimationController::scheduleRun() {
  debounce_.start();
}

void ReestimationController::run() {
  std::vector<std::shared_ptr<const Capture>> captures;
  for (int k = 0; k < session_.captureCount(); ++k)
    captures.push_back(session_.capture(k));
  if (captures.empty()) return;
  ExemplarReestimatorOptions options;
  options.thresholdMetres = threshold();
  const std::shared_ptr<const PersonClouds> clouds = clouds_;
  const bool refine = parameters_.refine();
  job_.start([this, captures, clouds, options,
              refine](const ProgressReporter& progress) -> std::function<void()> {
    auto outcome = std::make_shared<const ReestimationOutcome>(
        runReestimation(captures, clouds, options, refine, progress));
    return [this, outcome, captures] {
      // A session opened meanwhile cancels this job; the captures are checked all the same.
      for (std::size_t k = 0; k < captures.size(); ++k) {
        if (session_.capture(static_cast<int>(k)) != captures[k]) return;
      }
      if (outcome->clouds) clouds_ = outcome->clouds;
      outcome_ = outcome;
      emit updated();
    };
  });
}

std::shared_ptr<const CaptureReestimation> ReestimationController::capture(int index) const {
  if (!outcome_ || index < 0 || index >= static_cast<int>(outcome_->captures.size())) {
    return nullptr;
  }
  return outcome_->captures[static_cast<std::size_t>(index)];
}

std::shared_ptr<const SkeletonTrack> ReestimationController::track(int index) const {
  auto result = capture(index);
  if (!result) return nullptr;
  return {result, &result->track};  // aliasing: lives as long as the result
}

std::shared_ptr<const PersonCloudSequence> ReestimationController::personClouds(int index) const {
  if (!clouds_ || index < 0 || index >= static_cast<int>(clouds_->size())) return nullptr;
  return (*clouds_)[static_cast<std::size_t>(index)];
}

namespace {

QString metres(double value) {
  return std::isfinite(value) ? QStringLiteral("%1 m").arg(value, 0, 'f', 3) : QStringLiteral("-");
}

}  // namespace

QString ReestimationController::frameNote(FrameRef ref) const {
  const auto result = capture(ref.capture);
  if (!result || ref.frame < 0 || ref.frame >= static_cast<std::int64_t>(result->frames.size())) {
    return {};
  }
  const FrameReestimation& frame = result->frames[static_cast<std::size_t>(ref.frame)];
  QString text = frameStatusBadge(frame.status) + QStringLiteral(" · ");
  if (frame.status == FrameStatus::Reestimated) {
    text += QStringLiteral("%1 → %2").arg(metres(frame.fitBefore), metres(frame.fitAfter));
  } else {
    text += metres(frame.fitBefore);
  }
  return text;
}

QString ReestimationController::frameDetail(FrameRef ref) const {
  const auto result = capture(ref.capture);
  if (!result || ref.frame < 0 || ref.frame >= static_cast<std::int64_t>(result->frames.size())) {
    return {};
  }
  const FrameReestimation& frame = result->frames[static_cast<std::size_t>(ref.frame)];
  switch (frame.status) {
    case FrameStatus::Valid:
      return tr("The sensor skeleton fits the person's points (%1 <= %2 m).")
          .arg(metres(frame.fitBefore))
          .arg(threshold());
    case FrameStatus::Exemplar:
      return tr("The sensor skeleton fits (%1) and was taken by a failing frame.")
          .arg(metres(frame.fitBefore));
    case FrameStatus::Reestimated:
      return tr("The sensor skeleton did not fit (%1); the exemplar of frame %2 does (%3).")
          .arg(metres(frame.fitBefore))
          .arg(frame.exemplarFrame)
          .arg(metres(frame.fitAfter));
    case FrameStatus::Rejected:
      return tr("Rejected: %1 (sensor fit %2).")
          .arg(QString::fromUtf8(toString(frame.reason)), metres(frame.fitBefore));
    case FrameStatus::Refined:
      return tr("The sensor skeleton did not fit (%1); a body fitted to the points does (%2).")
          .arg(metres(frame.fitBefore))
          .arg(metres(frame.fitAfter));
  }
  return {};
}

}  // namespace segue::app
