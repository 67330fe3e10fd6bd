#pragma once
// One strip per capture under the timeline: its labelled segments and markers, the per-frame
// status of re-estimation (valid, exemplar, re-estimated, rejected) and the fit-accuracy curve
// once they are computed, and the playhead. Clicking or dragging in a strip selects that
// capture and frame.

#include <QString>
#include <QWidget>

class QPainter;

#include <cstdint>
#include <vector>

#include "segue/session/ParameterKeys.h"

namespace segue::app {

// What one strip shows; statuses and fit are empty until re-estimation has run.
struct StripData {
  QString name;
  std::int64_t frames = 0;
  struct Span {
    std::int64_t first = 0;
    std::int64_t last = 0;
    QString label;
  };
  std::vector<Span> segments;
  std::vector<std::int64_t> markers;
  // Per frame: 0 valid, 1 exemplar, 2 re-estimated, 3 rejected (FrameStatus order).
  std::vector<std::uint8_t> statuses;
  std::vector<double> fit;  // per-frame fit distance (metres); NaN where undefined
  double fitThreshold = parameter_defaults::kFitThreshold;
};

class TimelineStrips : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineStrips(QWidget* parent = nullptr);

  void setStrips(std::vector<StripData> strips);
  void setStatuses(int strip, std::vector<std::uint8_t> statuses, std::vector<double> fit,
                   double threshold);
  void setPlayhead(int strip, std::int64_t frame);
  // The frames first..last of one strip shaded as the selected range (strip -1: none).
  void setSelection(int strip, std::int64_t first, std::int64_t last);
  int stripCount() const { return static_cast<int>(strips_.size()); }
  const StripData& strip(int index) const { return strips_[static_cast<std::size_t>(index)]; }

  // The strip and frame under a widget position (strip -1 when none).
  std::pair<int, std::int64_t> hit(QPoint position) const;
  // Where strip `index` is drawn, names aside.
  QRect stripRect(int index) const;

  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 signals:
  void frameClicked(int strip, std::int64_t frame);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  void paintLegend(QPainter& painter);
  // Frame f occupies the cell [cellLeft(f), cellLeft(f + 1)) of its strip.
  double cellLeft(const QRect& rect, std::int64_t frame, std::int64_t frames) const;
  double cellCentre(const QRect& rect, std::int64_t frame, std::int64_t frames) const;
  std::int64_t frameAt(const QRect& rect, int x, std::int64_t frames) const;

  std::vector<StripData> strips_;
  int playheadStrip_ = -1;
  std::int64_t playheadFrame_ = 0;
  int dragStrip_ = -1;
  int selectionStrip_ = -1;
  std::int64_t selectionFirst_ = 0;
  std::int64_t selectionLast_ = 0;
};

}  // namespace segue::app
