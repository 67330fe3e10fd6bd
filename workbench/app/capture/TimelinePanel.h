#pragma once
// Transport for the main capture view: play, pause, step, loop, speed, a scrub slider and a
// strip per capture. Playback follows the wall clock (frames are skipped rather than the
// clock slowed when a frame takes long to show).

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

#include <cstdint>

#include "capture/TimelineStrips.h"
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

 signals:
  void playingChanged(bool playing);

 private:
  void rebuildStrips();
  void showPrimary(FrameRef ref);
  void advance();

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
};

}  // namespace segue::app
