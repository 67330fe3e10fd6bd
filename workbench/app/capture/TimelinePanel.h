#pragma once
// Transport for the main capture view: play, pause, step, loop, speed, a scrub slider, a
// strip per capture, and a range of frames to save (in and out points). Playback follows the wall
// clock (frames are skipped rather than the clock slowed when a frame takes long to show).

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

#include <cstdint>
#include <optional>

#include "capture/TimelineStrips.h"
#include "runtime/JobSlot.h"
#include "segue/capture/FrameRange.h"
#include "session/SessionController.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QSlider;
class QSpinBox;
class QToolButton;

namespace segue::app {

class TimelinePanel : public QWidget {
  Q_OBJECT

 public:
  explicit TimelinePanel(SessionController& session, QWidget* parent = nullptr);

  bool playing() const { return timer_.isActive(); }
  bool looping() const;
  double speed() const;
  TimelineStrips& strips() { return *strips_; }
  QSlider& slider() { return *slider_; }

  // The range to save (Kinect Studio's in and out points), on the main view's capture.
  struct Selection {
    int capture = 0;
    FrameRange frames;
  };
  const std::optional<Selection>& selection() const { return selection_; }
  // Writes the selection in the background (job()): into a folder without an extension as a
  // native capture, otherwise through the exporter the extension chooses (a PLY or PCD file
  // per frame, one BVH or NumPy file). False, with the reason, when it cannot start.
  bool exportSelection(const QString& target, QString* error);
  JobSlot& job() { return rangeJob_; }

 public slots:
  void play();
  void pause();
  void togglePlay();
  void stepForward() { session_.stepPrimary(1); }
  void stepBack() { session_.stepPrimary(-1); }
  void goToStart() { session_.setPrimaryFrame(0); }
  void goToEnd();
  void setLooping(bool loop);
  void setSpeed(double factor);
  // The selection starts (in) or ends (out) at the main view's frame; the other end stays
  // where it was or, when that would leave no range, goes to the capture's start or end.
  void setInPoint();
  void setOutPoint();
  void clearSelection();
  // Asks where to save the selection and starts the export.
  void chooseExportSelection();

 signals:
  void playingChanged(bool playing);
  // The selection export ended: what was written, or why not.
  void selectionExported(bool ok, const QString& message);

 private:
  void rebuildStrips();
  void showPrimary(FrameRef ref);
  void advance();
  void showSelection();

  SessionController& session_;
  QToolButton* playButton_ = nullptr;
  QCheckBox* loopBox_ = nullptr;
  QComboBox* speedBox_ = nullptr;
  QSlider* slider_ = nullptr;
  QSpinBox* frameBox_ = nullptr;
  QLabel* timeLabel_ = nullptr;
  TimelineStrips* strips_ = nullptr;
  QTimer timer_;
  QElapsedTimer clock_;
  std::int64_t playStartFrame_ = 0;
  std::optional<Selection> selection_;
  QLabel* selectionLabel_ = nullptr;
  QToolButton* saveRangeButton_ = nullptr;
  JobSlot rangeJob_{QStringLiteral("saving the range")};
};

}  // namespace segue::app
