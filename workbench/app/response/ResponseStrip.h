#pragma once
// The Response panel's scrolling strip: the last seconds of each gesture's lead over its
// runner-up (what the detector's margin is set against; a dashed line marks where a gesture may
// fire), the recognised events as labelled ticks in the gesture's colour, and the person
// capture's tagged actions, when it has them, as grey marks below: truth and answer side by side.

#include <QString>
#include <QWidget>

#include <utility>
#include <vector>

namespace segue::app {

class ResponseStrip : public QWidget {
  Q_OBJECT

 public:
  explicit ResponseStrip(QWidget* parent = nullptr);

  struct Event {
    double time = 0.0;
    int gesture = 0;
  };
  void setGestures(std::vector<QString> names, double fireLead);
  // `leads`: frames x gestures, NaN while silent.
  void setData(const std::vector<double>* times, const std::vector<float>* leads,
               std::vector<Event> events, std::vector<std::pair<double, int>> tagged, double now);
  double window() const { return window_; }  // seconds shown
  QSize sizeHint() const override { return {600, 150}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::vector<QString> names_;
  double fireLead_ = 0.2;
  const std::vector<double>* times_ = nullptr;
  const std::vector<float>* leads_ = nullptr;
  std::vector<Event> events_;
  std::vector<std::pair<double, int>> tagged_;
  double now_ = 0.0;
  double window_ = 10.0;
};

}  // namespace segue::app
