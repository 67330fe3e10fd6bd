#include "similarity/HeatmapWidget.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace segue::app {

namespace {
constexpr double kLeft = 52.0;
constexpr double kRight = 86.0;  // the colour bar and its labels
constexpr double kTop = 8.0;
constexpr double kBottom = 28.0;

QColor qcolour(render::Rgb c) {
  return {c.r, c.g, c.b};
}

// About `count` round tick values in [low, high].
std::vector<double> ticksFor(double low, double high, int count) {
  std::vector<double> ticks;
  if (!(high > low)) return ticks;
  const double rough = (high - low) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(rough)));
  double step = magnitude;
  for (const double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * magnitude;
    if (step >= rough) break;
  }
  for (double t = std::ceil(low / step) * step; t <= high + 1e-9 * step; t += step) {
    ticks.push_back(t);
  }
  return ticks;
}
}  // namespace

HeatmapWidget::HeatmapWidget(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(200, 90);
  setFocusPolicy(Qt::ClickFocus);
}

void HeatmapWidget::setMatrix(std::vector<float> values, std::int64_t rows, std::int64_t cols,
                              std::int64_t blockRows, std::int64_t blockCols) {
  values_ = std::move(values);
  rows_ = rows;
  cols_ = cols;
  blockRows_ = std::max<std::int64_t>(1, blockRows);
  blockCols_ = std::max<std::int64_t>(1, blockCols);
  range_ = render::finiteRange(values_);
  std::vector<render::Rgb> colours(values_.size());
  render::colourise(values_, range_.valid() ? range_ : render::ValueRange{0, 1, true},
                    render::ColorMap::of(render::ColorMapKind::Viridis),
                    render::HeatmapStyle{}.missingColour, colours);
  image_ = QImage(static_cast<int>(cols_), static_cast<int>(rows_), QImage::Format_RGB32);
  for (std::int64_t i = 0; i < rows_; ++i) {
    // Row 0 at the bottom of the picture.
    auto* line = reinterpret_cast<QRgb*>(image_.scanLine(static_cast<int>(rows_ - 1 - i)));
    for (std::int64_t j = 0; j < cols_; ++j) {
      const render::Rgb c = colours[static_cast<std::size_t>(i * cols_ + j)];
      line[j] = qRgb(c.r, c.g, c.b);
    }
  }
  resetView();
}

void HeatmapWidget::clear() {
  values_.clear();
  rows_ = cols_ = 0;
  image_ = QImage();
  marks_.clear();
  selection_.reset();
  update();
}

void HeatmapWidget::setPlaceholder(QString text) {
  placeholder_ = std::move(text);
  update();
}

void HeatmapWidget::setMarks(std::vector<render::HeatmapMark> marks) {
  marks_ = std::move(marks);
  update();
}

void HeatmapWidget::setSelection(std::optional<std::pair<std::int64_t, std::int64_t>> cell) {
  selection_ = cell;
  update();
}

void HeatmapWidget::resetView() {
  zoom_ = 1.0;
  centre_ = QPointF(frameCols() / 2.0, frameRows() / 2.0);
  update();
}

QRectF HeatmapWidget::plotArea() const {
  return QRectF(kLeft, kTop, std::max(10.0, width() - kLeft - kRight),
                std::max(10.0, height() - kTop - kBottom));
}

QPointF HeatmapWidget::toWidget(QPointF cell) const {
  const QRectF area = plotArea();
  const double sx = area.width() / std::max<double>(1.0, frameCols()) * zoom_;
  const double sy = area.height() / std::max<double>(1.0, frameRows()) * zoom_;
  return {area.center().x() + (cell.x() - centre_.x()) * sx,
          area.center().y() - (cell.y() - centre_.y()) * sy};
}

QPointF HeatmapWidget::toCell(QPointF position) const {
  const QRectF area = plotArea();
  const double sx = area.width() / std::max<double>(1.0, frameCols()) * zoom_;
  const double sy = area.height() / std::max<double>(1.0, frameRows()) * zoom_;
  return {centre_.x() + (position.x() - area.center().x()) / sx,
          centre_.y() - (position.y() - area.center().y()) / sy};
}

std::optional<std::pair<std::int64_t, std::int64_t>> HeatmapWidget::cellAt(QPointF position) const {
  if (!hasMatrix() || !plotArea().contains(position)) return std::nullopt;
  const QPointF cell = toCell(position);
  const auto col = static_cast<std::int64_t>(std::floor(cell.x()));
  const auto row = static_cast<std::int64_t>(std::floor(cell.y()));
  if (row < 0 || col < 0 || row >= frameRows() || col >= frameCols()) return std::nullopt;
  return std::pair{row, col};
}

float HeatmapWidget::valueAt(std::int64_t row, std::int64_t col) const {
  const std::int64_t i = row / blockRows_;
  const std::int64_t j = col / blockCols_;
  if (i < 0 || j < 0 || i >= rows_ || j >= cols_) return std::nanf("");
  return values_[static_cast<std::size_t>(i * cols_ + j)];
}

QPointF HeatmapWidget::positionOf(std::int64_t row, std::int64_t col) const {
  return toWidget(QPointF(static_cast<double>(col) + 0.5, static_cast<double>(row) + 0.5));
}

void HeatmapWidget::clampPan() {
  const double halfW = frameCols() / (2.0 * zoom_);
  const double halfH = frameRows() / (2.0 * zoom_);
  centre_.setX(std::clamp(centre_.x(), halfW, std::max(halfW, frameCols() - halfW)));
  centre_.setY(std::clamp(centre_.y(), halfH, std::max(halfH, frameRows() - halfH)));
}

void HeatmapWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().window());
  const QRectF area = plotArea();
  painter.fillRect(area, QColor(40, 40, 44));
  if (!hasMatrix()) {
    painter.setPen(palette().text().color());
    painter.drawText(area, Qt::AlignCenter,
                     placeholder_.isEmpty() ? tr("no similarity computed") : placeholder_);
    return;
  }
  painter.save();
  painter.setClipRect(area);
  const QRectF target(toWidget(QPointF(0.0, static_cast<double>(frameRows()))),
                      toWidget(QPointF(static_cast<double>(frameCols()), 0.0)));
  painter.setRenderHint(QPainter::SmoothPixmapTransform, false);
  painter.drawImage(target, image_);
  painter.setRenderHint(QPainter::Antialiasing, true);
  for (const render::HeatmapMark& mark : marks_) {
    const render::HeatmapMarkStyle style = render::heatmapMarkStyle(mark.kind);
    const QPointF at = positionOf(mark.row, mark.col);
    const double r = style.size / 2.0;
    painter.setPen(QPen(Qt::black, 1.5));
    painter.setBrush(qcolour(style.colour));
    switch (mark.kind) {
      case render::HeatmapMarkKind::SelfLoop:
        painter.drawEllipse(at, r, r);
        break;
      case render::HeatmapMarkKind::Transition: {
        const QPointF diamond[4] = {at + QPointF(0, -r), at + QPointF(r, 0), at + QPointF(0, r),
                                    at + QPointF(-r, 0)};
        painter.drawPolygon(diamond, 4);
        break;
      }
      case render::HeatmapMarkKind::Highlight:
        painter.drawRect(QRectF(at.x() - r, at.y() - r, 2 * r, 2 * r));
        break;
    }
  }
  if (selection_) {
    const QPointF at = positionOf(selection_->first, selection_->second);
    painter.setPen(QPen(QColor(0, 220, 255), 2));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(QRectF(at.x() - 8, at.y() - 8, 16, 16));
  }
  painter.restore();

  // Axes in frame indices of the visible part.
  painter.setPen(palette().text().color());
  painter.drawRect(area);
  const QPointF low = toCell(area.bottomLeft());
  const QPointF high = toCell(area.topRight());
  for (const double t : ticksFor(low.x(), high.x(), 6)) {
    const double x = toWidget(QPointF(t, 0)).x();
    painter.drawLine(QPointF(x, area.bottom()), QPointF(x, area.bottom() + 4));
    painter.drawText(QRectF(x - 30, area.bottom() + 4, 60, 16), Qt::AlignCenter,
                     QString::number(t, 'g', 6));
  }
  for (const double t : ticksFor(low.y(), high.y(), 6)) {
    const double y = toWidget(QPointF(0, t)).y();
    painter.drawLine(QPointF(area.left() - 4, y), QPointF(area.left(), y));
    painter.drawText(QRectF(0, y - 8, area.left() - 6, 16), Qt::AlignRight | Qt::AlignVCenter,
                     QString::number(t, 'g', 6));
  }
  // Colour bar.
  const QRectF bar(area.right() + 12, area.top(), 14, area.height());
  const render::ColorMap map = render::ColorMap::of(render::ColorMapKind::Viridis);
  for (int y = 0; y < static_cast<int>(bar.height()); ++y) {
    painter.setPen(qcolour(map.at(1.0 - y / std::max(1.0, bar.height() - 1.0))));
    painter.drawLine(QPointF(bar.left(), bar.top() + y), QPointF(bar.right(), bar.top() + y));
  }
  painter.setPen(palette().text().color());
  painter.drawRect(bar);
  if (range_.valid()) {
    for (const double t : ticksFor(range_.low, range_.high, 5)) {
      const double y = bar.bottom() - range_.normalise(t) * bar.height();
      painter.drawText(QRectF(bar.right() + 4, y - 8, kRight - 30, 16), Qt::AlignVCenter,
                       QString::number(t, 'g', 3));
    }
  }
}

void HeatmapWidget::wheelEvent(QWheelEvent* event) {
  if (!hasMatrix()) return;
  const QPointF at = event->position();
  const QPointF anchor = toCell(at);
  const double factor = std::pow(1.25, event->angleDelta().y() / 120.0);
  // Zoom until a frame pair is 40 pixels wide, no further.
  const double maxZoom =
      std::max(1.0, 40.0 * std::max<double>(frameCols(), frameRows()) / plotArea().width());
  zoom_ = std::clamp(zoom_ * factor, 1.0, maxZoom);
  // Keep the frame pair under the cursor where it is.
  const QRectF area = plotArea();
  const double sx = area.width() / std::max<double>(1.0, frameCols()) * zoom_;
  const double sy = area.height() / std::max<double>(1.0, frameRows()) * zoom_;
  centre_ = QPointF(anchor.x() - (at.x() - area.center().x()) / sx,
                    anchor.y() + (at.y() - area.center().y()) / sy);
  clampPan();
  update();
  event->accept();
}

void HeatmapWidget::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  dragFrom_ = event->pos();
  dragCentre_ = centre_;
  dragged_ = false;
}

void HeatmapWidget::mouseMoveEvent(QMouseEvent* event) {
  if (dragFrom_ && (event->buttons() & Qt::LeftButton)) {
    const QPointF delta = event->pos() - *dragFrom_;
    if (delta.manhattanLength() > 3) dragged_ = true;
    if (dragged_) {
      const QRectF area = plotArea();
      const double sx = area.width() / std::max<double>(1.0, frameCols()) * zoom_;
      const double sy = area.height() / std::max<double>(1.0, frameRows()) * zoom_;
      centre_ = dragCentre_ + QPointF(-delta.x() / sx, delta.y() / sy);
      clampPan();
      update();
    }
  }
  if (const auto cell = cellAt(event->pos())) {
    emit hovered(cell->first, cell->second, valueAt(cell->first, cell->second));
  } else {
    emit left();
  }
}

void HeatmapWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || !dragFrom_) return;
  const bool click = !dragged_;
  dragFrom_.reset();
  if (!click) return;
  if (const auto cell = cellAt(event->pos())) emit cellClicked(cell->first, cell->second);
}

void HeatmapWidget::leaveEvent(QEvent*) {
  emit left();
}

}  // namespace segue::app
