#include "capture/TimelinePanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QToolButton>
#include <QVBoxLayout>

#include <QFileDialog>
#include <QMessageBox>

#include <cmath>

#include "segue/capture/NativeFormat.h"
#include "segue/plugin/FrameExport.h"

namespace segue::app {

TimelinePanel::TimelinePanel(SessionController& session, QWidget* parent)
    : QWidget(parent), session_(session) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* controls = new QHBoxLayout;
  auto button = [this, controls](QStyle::StandardPixmap icon, const QString& tip) {
    auto* b = new QToolButton(this);
    b->setIcon(style()->standardIcon(icon));
    b->setToolTip(tip);
    controls->addWidget(b);
    return b;
  };
  connect(button(QStyle::SP_MediaSkipBackward, tr("First frame (Home)")), &QToolButton::clicked,
          this, &TimelinePanel::goToStart);
  connect(button(QStyle::SP_MediaSeekBackward, tr("Previous frame (Left)")), &QToolButton::clicked,
          this, &TimelinePanel::stepBack);
  playButton_ = button(QStyle::SP_MediaPlay, tr("Play / pause (Space)"));
  playButton_->setObjectName(QStringLiteral("playButton"));
  connect(playButton_, &QToolButton::clicked, this, &TimelinePanel::togglePlay);
  connect(button(QStyle::SP_MediaSeekForward, tr("Next frame (Right)")), &QToolButton::clicked,
          this, &TimelinePanel::stepForward);
  connect(button(QStyle::SP_MediaSkipForward, tr("Last frame (End)")), &QToolButton::clicked, this,
          &TimelinePanel::goToEnd);
  loopBox_ = new QCheckBox(tr("Loop"), this);
  loopBox_->setChecked(true);
  speedBox_ = new QComboBox(this);
  for (const double factor : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    speedBox_->addItem(QStringLiteral("%1x").arg(factor), factor);
  }
  speedBox_->setCurrentIndex(2);
  speedBox_->setToolTip(tr("Playback speed"));
  connect(speedBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    if (playing()) play();  // restart the clock at the new speed
  });
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setObjectName(QStringLiteral("frameSlider"));
  slider_->setFocusPolicy(Qt::NoFocus);  // arrows belong to the window's shortcuts
  slider_->setMinimumWidth(60);          // the scrub bar never collapses in a narrow dock
  controls->addWidget(slider_, 1);
  frameBox_ = new QSpinBox(this);
  frameBox_->setKeyboardTracking(false);
  controls->addWidget(frameBox_);
  timeLabel_ = new QLabel(this);
  timeLabel_->setMinimumWidth(45);
  controls->addWidget(timeLabel_);
  layout->addLayout(controls);
  // The range to save: in and out points at the main view's frame, then Save range as.
  auto* range = new QHBoxLayout;
  auto rangeButton = [this, range](const QString& text, const QString& tip) {
    auto* b = new QToolButton(this);
    b->setText(text);
    b->setToolTip(tip);
    range->addWidget(b);
    return b;
  };
  connect(rangeButton(tr("[ In"), tr("The range to save starts at this frame (I)")),
          &QToolButton::clicked, this, &TimelinePanel::setInPoint);
  connect(rangeButton(tr("Out ]"), tr("The range to save ends at this frame (O)")),
          &QToolButton::clicked, this, &TimelinePanel::setOutPoint);
  saveRangeButton_ = rangeButton(tr("Save range as..."),
                                 tr("Write the range as a native capture folder, a PLY or PCD "
                                    "file per frame, or one BVH or NumPy file"));
  saveRangeButton_->setObjectName(QStringLiteral("saveRangeButton"));
  connect(saveRangeButton_, &QToolButton::clicked, this, &TimelinePanel::chooseExportSelection);
  selectionLabel_ = new QLabel(this);
  // The range's text gives way in a narrow dock (it is repeated as the tooltip).
  selectionLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  selectionLabel_->setMinimumWidth(40);
  range->addWidget(selectionLabel_, 1);
  // How it plays, on the second row: the first keeps its room for the scrub bar.
  range->addWidget(loopBox_);
  range->addWidget(speedBox_);
  layout->addLayout(range);
  strips_ = new TimelineStrips(this);
  layout->addWidget(strips_, 1);

  connect(slider_, &QSlider::valueChanged, this,
          [this](int value) { session_.setPrimaryFrame(value); });
  connect(frameBox_, qOverload<int>(&QSpinBox::valueChanged), this,
          [this](int value) { session_.setPrimaryFrame(value); });
  connect(strips_, &TimelineStrips::frameClicked, this, [this](int strip, std::int64_t frame) {
    session_.setPrimary({.capture = strip, .frame = frame});
  });
  connect(&session_, &SessionController::sessionChanged, this, [this] {
    clearSelection();
    rebuildStrips();
  });
  connect(&session_, &SessionController::primaryChanged, this, &TimelinePanel::showPrimary);
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &TimelinePanel::advance);
  const auto jobEnded = [this](const QString&, const QString& message) {
    showSelection();
    emit selectionExported(false, message);
  };
  connect(&rangeJob_, &JobSlot::failed, this, jobEnded);
  connect(&rangeJob_, &JobSlot::cancelled, this, [jobEnded](const QString& name) {
    jobEnded(name, tr("saving the range was cancelled"));
  });
  rebuildStrips();
  showPrimary(session_.primary());
  showSelection();
}

void TimelinePanel::setInPoint() {
  const FrameRef at = session_.primary();
  const auto capture = session_.capture(at.capture);
  if (!capture || capture->frameCount() == 0) return;
  FrameRange frames{at.frame, capture->frameCount() - 1};
  if (selection_ && selection_->capture == at.capture && selection_->frames.last >= at.frame)
    frames.last = selection_->frames.last;
  selection_ = Selection{at.capture, frames};
  showSelection();
}

void TimelinePanel::setOutPoint() {
  const FrameRef at = session_.primary();
  const auto capture = session_.capture(at.capture);
  if (!capture || capture->frameCount() == 0) return;
  FrameRange frames{0, at.frame};
  if (selection_ && selection_->capture == at.capture && selection_->frames.first <= at.frame)
    frames.first = selection_->frames.first;
  selection_ = Selection{at.capture, frames};
  showSelection();
}

void TimelinePanel::clearSelection() {
  selection_.reset();
  showSelection();
}

void TimelinePanel::showSelection() {
  if (!selection_) {
    strips_->setSelection(-1, 0, 0);
    selectionLabel_->setText(tr("no range"));
    selectionLabel_->setToolTip(tr("No range to save: set In and Out (keys I and O)"));
    saveRangeButton_->setEnabled(false);
    return;
  }
  const auto capture = session_.capture(selection_->capture);
  const double fps = capture ? capture->fps() : 30.0;
  strips_->setSelection(selection_->capture, selection_->frames.first, selection_->frames.last);
  selectionLabel_->setText(
      tr("range: %1, frames %2..%3 (%4 frames, %5 s)")
          .arg(session_.captureName(selection_->capture))
          .arg(selection_->frames.first)
          .arg(selection_->frames.last)
          .arg(selection_->frames.count())
          .arg(static_cast<double>(selection_->frames.count()) / fps, 0, 'f', 2));
  selectionLabel_->setToolTip(selectionLabel_->text());
  saveRangeButton_->setEnabled(!rangeJob_.running());
}

bool TimelinePanel::exportSelection(const QString& target, QString* error) {
  const auto fail = [error](const QString& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!selection_) return fail(tr("no range selected: set In and Out first"));
  const auto capture = session_.capture(selection_->capture);
  if (!capture) return fail(tr("the range's capture is not loaded"));
  const std::filesystem::path out = target.toStdString();
  const FrameRange frames = selection_->frames;
  const bool folder = out.extension().empty();
  std::error_code ignored;
  if (folder && std::filesystem::exists(out, ignored) &&
      !(std::filesystem::is_directory(out, ignored) && std::filesystem::is_empty(out, ignored))) {
    return fail(tr("%1 exists and is not empty: choose a new folder").arg(target));
  }
  saveRangeButton_->setEnabled(false);
  rangeJob_.start([this, capture, frames, out, folder](const ProgressReporter& progress) {
    Status status;
    QString written;
    if (folder) {
      auto cut = captureFrames(*capture, frames);
      status = cut ? writeNativeCapture(*cut, out, {}, progress) : cut.status();
      written = tr("a native capture in %1").arg(QString::fromStdString(out.string()));
    } else {
      auto exported =
          exportFrames(processPluginRegistry(), *capture, nullptr, frames, out, {}, {}, progress);
      status = exported ? Status::ok() : exported.status();
      if (exported) {
        written = exported->filesWritten > 1
                      ? tr("%1 files like %2 (%3)")
                            .arg(exported->filesWritten)
                            .arg(QString::fromStdString(
                                frameSequenceFile(out, frames.first).filename().string()))
                            .arg(QString::fromStdString(exported->exporter))
                      : tr("%1 (%2)").arg(QString::fromStdString(out.string()),
                                          QString::fromStdString(exported->exporter));
      }
    }
    return std::function<void()>([this, status, written, frames] {
      showSelection();
      emit selectionExported(
          status.isOk(),
          status.isOk()
              ? tr("frames %1..%2 saved as %3").arg(frames.first).arg(frames.last).arg(written)
              : QString::fromStdString(status.describe()));
    });
  });
  return true;
}

void TimelinePanel::chooseExportSelection() {
  if (!selection_) return;
  const QString target = QFileDialog::getSaveFileName(
      this, tr("Save range as"), session_.captureName(selection_->capture) + tr("-range"),
      tr("Native capture folder (*);;PLY cloud per frame (*.ply);;PCD cloud per frame (*.pcd);;"
         "Skeleton as BVH (*.bvh);;Skeleton as NumPy arrays (*.npz)"));
  if (target.isEmpty()) return;
  QString error;
  if (!exportSelection(target, &error)) QMessageBox::warning(this, tr("Save range"), error);
}

bool TimelinePanel::looping() const {
  return loopBox_->isChecked();
}
double TimelinePanel::speed() const {
  return speedBox_->currentData().toDouble();
}
void TimelinePanel::setLooping(bool loop) {
  loopBox_->setChecked(loop);
}

void TimelinePanel::setSpeed(double factor) {
  int best = 0;
  for (int k = 0; k < speedBox_->count(); ++k) {
    if (std::abs(speedBox_->itemData(k).toDouble() - factor) <
        std::abs(speedBox_->itemData(best).toDouble() - factor)) {
      best = k;
    }
  }
  speedBox_->setCurrentIndex(best);
}

void TimelinePanel::goToEnd() {
  const auto capture = session_.capture(session_.primary().capture);
  if (capture) session_.setPrimaryFrame(capture->frameCount() - 1);
}

void TimelinePanel::play() {
  const auto capture = session_.capture(session_.primary().capture);
  if (!capture || capture->frameCount() < 2) return;
  if (session_.primary().frame >= capture->frameCount() - 1) session_.setPrimaryFrame(0);
  playStartFrame_ = session_.primary().frame;
  clock_.start();
  const bool wasPlaying = playing();
  timer_.start(static_cast<int>(std::max(5.0, 1000.0 / (capture->fps() * speed()))));
  playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
  if (!wasPlaying) emit playingChanged(true);
}

void TimelinePanel::pause() {
  if (!playing()) return;
  timer_.stop();
  playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  emit playingChanged(false);
}

void TimelinePanel::togglePlay() {
  if (playing())
    pause();
  else
    play();
}

void TimelinePanel::advance() {
  const auto capture = session_.capture(session_.primary().capture);
  if (!capture) {
    pause();
    return;
  }
  const std::int64_t frames = capture->frameCount();
  const double elapsed = static_cast<double>(clock_.elapsed()) / 1000.0;
  std::int64_t frame =
      playStartFrame_ + static_cast<std::int64_t>(std::floor(elapsed * capture->fps() * speed()));
  if (frame >= frames) {
    if (!looping()) {
      session_.setPrimaryFrame(frames - 1);
      pause();
      return;
    }
    frame %= frames;
  }
  session_.setPrimaryFrame(frame);
}

void TimelinePanel::rebuildStrips() {
  std::vector<StripData> strips;
  for (int k = 0; k < session_.captureCount(); ++k) {
    const auto capture = session_.capture(k);
    StripData strip;
    strip.name = session_.captureName(k);
    if (capture) {
      strip.frames = capture->frameCount();
      for (const FrameSegment& segment : capture->segments()) {
        strip.segments.push_back({.first = segment.first,
                                  .last = segment.last,
                                  .label = QString::fromStdString(segment.label)});
      }
      for (const FrameMarker& marker : capture->markers())
        strip.markers.push_back(marker.frame);
    }
    strips.push_back(std::move(strip));
  }
  strips_->setStrips(std::move(strips));
  showPrimary(session_.primary());
}

void TimelinePanel::showPrimary(FrameRef ref) {
  const auto capture = session_.capture(ref.capture);
  const int last =
      capture ? static_cast<int>(std::max<std::int64_t>(0, capture->frameCount() - 1)) : 0;
  {
    const QSignalBlocker blockSlider(slider_);
    const QSignalBlocker blockBox(frameBox_);
    slider_->setRange(0, last);
    frameBox_->setRange(0, last);
    slider_->setValue(static_cast<int>(ref.frame));
    frameBox_->setValue(static_cast<int>(ref.frame));
  }
  setEnabled(capture != nullptr);
  timeLabel_->setText(capture ? QStringLiteral("%1 s").arg(ref.frame / capture->fps(), 0, 'f', 2)
                              : QString());
  strips_->setPlayhead(ref.capture, ref.frame);
}

}  // namespace segue::app
