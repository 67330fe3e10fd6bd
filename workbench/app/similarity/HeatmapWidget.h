#pragma once
// An interactive heatmap of a matrix (DistMotion of two clips): colour map with a colour bar,
// zoom with the wheel about the cursor, pan by dragging, a readout of (i, j, value) under the
// cursor, marks on chosen cells, and a click that names the cell. Row 0 is at the bottom, as in
// the exported figures.

#include <QImage>
#include <QPointF>
#include <QWidget>

#include <cstdint>
#include <optional>
#include <vector>

#include "segue/render/ColorMap.h"
#include "segue/render/Heatmap.h"

namespace segue::app {

class HeatmapWidget : public QWidget {
  Q_OBJECT

 public:
  explicit HeatmapWidget(QWidget* parent = nullptr);

  // values: row-major rows x cols displayed cells; each covers blockRows x blockCols frames.
  void setMatrix(std::vector<float> values, std::int64_t rows, std::int64_t cols,
                 std::int64_t blockRows = 1, std::int64_t blockCols = 1);
  void clear();
  // What the empty heatmap says (by default that no similarity was computed).
  void setPlaceholder(QString text);
  void setMarks(std::vector<render::HeatmapMark> marks);  // in frame coordinates
  void setSelection(std::optional<std::pair<std::int64_t, std::int64_t>> cell);
  const std::optional<std::pair<std::int64_t, std::int64_t>>& selection() const {
    return selection_;
  }
  void resetView();

  bool hasMatrix() const { return rows_ > 0; }
  std::int64_t frameRows() const { return rows_ * blockRows_; }
  std::int64_t frameCols() const { return cols_ * blockCols_; }
  const render::ValueRange& range() const { return range_; }
  double zoom() const { return zoom_; }
  // Frame pair under a widget position (nullopt outside the matrix), and its value.
  std::optional<std::pair<std::int64_t, std::int64_t>> cellAt(QPointF position) const;
  float valueAt(std::int64_t row, std::int64_t col) const;
  // Widget position of the centre of frame pair (row, col).
  QPointF positionOf(std::int64_t row, std::int64_t col) const;

  QSize sizeHint() const override { return {520, 480}; }

 signals:
  void hovered(std::int64_t row, std::int64_t col, float value);
  void left();
  void cellClicked(std::int64_t row, std::int64_t col);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  QRectF plotArea() const;
  // Matrix cell coordinates (x = col, y = row, continuous) <-> widget position.
  QPointF toWidget(QPointF cell) const;
  QPointF toCell(QPointF position) const;
  void clampPan();

  QString placeholder_;
  std::vector<float> values_;
  std::int64_t rows_ = 0;
  std::int64_t cols_ = 0;
  std::int64_t blockRows_ = 1;
  std::int64_t blockCols_ = 1;
  render::ValueRange range_;
  QImage image_;
  std::vector<render::HeatmapMark> marks_;
  std::optional<std::pair<std::int64_t, std::int64_t>> selection_;
  double zoom_ = 1.0;
  QPointF centre_;  // cell coordinates shown at the plot centre
  std::optional<QPointF> dragFrom_;
  QPointF dragCentre_;
  bool dragged_ = false;
};

}  // namespace segue::app
