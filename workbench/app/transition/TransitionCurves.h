#pragma once
// The curves under the transition preview: per-frame artifact curves of the playing animation
// (one lane each, own scale), the transitions' measurement windows shaded, the triggers marked
// and a playhead that follows playback; beside them, a metric against trigger time s from a
// sweep, with the current s and the threshold T. Clicking a lane seeks.

#include <QColor>
#include <QString>
#include <QWidget>

#include <vector>

namespace segue::app {

class TransitionCurves : public QWidget {
  Q_OBJECT

 public:
  struct Lane {
    QString title;
    QString unit;
    QColor colour;
    std::vector<double> values;  // one per time
  };
  struct Window {
    double start = 0.0;
    double end = 0.0;
  };

  explicit TransitionCurves(QWidget* parent = nullptr);

  void setAnimation(std::vector<double> times, std::vector<Lane> lanes, std::vector<Window> windows,
                    std::vector<double> triggers);
  void setPlayhead(double time);
  // A sweep: `values` at each s of `fractions` (empty clears it; `pending` draws a note).
  void setSweep(QString title, std::vector<double> fractions, std::vector<double> values,
                double currentFraction, double threshold, bool pending);

  double playhead() const { return playhead_; }
  const std::vector<Lane>& lanes() const { return lanes_; }
  const std::vector<double>& sweepValues() const { return sweepValues_; }
  QSize sizeHint() const override { return {520, 200}; }
  QSize minimumSizeHint() const override { return {200, 110}; }

 signals:
  void seekRequested(double time);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  QRect lanesArea() const;
  QRect sweepArea() const;
  double timeAt(int x) const;
  void paintLanes(class QPainter& painter, const QRect& area);
  void paintSweep(class QPainter& painter, const QRect& area);

  std::vector<double> times_;
  std::vector<Lane> lanes_;
  std::vector<Window> windows_;
  std::vector<double> triggers_;
  double playhead_ = 0.0;
  QString sweepTitle_;
  std::vector<double> sweepFractions_;
  std::vector<double> sweepValues_;
  double sweepCurrent_ = 0.0;
  double sweepThreshold_ = 0.6;
  bool sweepPending_ = false;
};

// "0.412", "12.3", "4.5e+04": a few significant digits for axis labels and readouts.
QString shortNumber(double value);

}  // namespace segue::app
