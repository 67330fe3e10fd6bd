#include "transition/TransitionCurves.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace segue::app {
namespace {

constexpr int kLabelWidth = 8;  // left of the lanes (titles are drawn inside them)
constexpr int kMargin = 4;

double maximumOf(const std::vector<double>& values) {
  double top = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) top = std::max(top, v);
  }
  return top;
}

}  // namespace

QString shortNumber(double value) {
  if (!std::isfinite(value)) return QStringLiteral("-");
  const double magnitude = std::abs(value);
  if (magnitude != 0.0 && (magnitude >= 1e4 || magnitude < 1e-3))
    return QString::number(value, 'e', 1);
  if (magnitude >= 100.0) return QString::number(value, 'f', 0);
  if (magnitude >= 10.0) return QString::number(value, 'f', 1);
  return QString::number(value, 'f', 3);
}

TransitionCurves::TransitionCurves(QWidget* parent) : QWidget(parent) {
  setMouseTracking(false);
  setFocusPolicy(Qt::NoFocus);  // the panel keeps the keyboard
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
}

void TransitionCurves::setAnimation(std::vector<double> times, std::vector<Lane> lanes,
                                    std::vector<Window> windows, std::vector<double> triggers) {
  times_ = std::move(times);
  lanes_ = std::move(lanes);
  windows_ = std::move(windows);
  triggers_ = std::move(triggers);
  update();
}

void TransitionCurves::setPlayhead(double time) {
  playhead_ = time;
  update(lanesArea());
}

void TransitionCurves::setSweep(QString title, std::vector<double> fractions,
                                std::vector<double> values, double currentFraction,
                                double threshold, bool pending) {
  sweepTitle_ = std::move(title);
  sweepFractions_ = std::move(fractions);
  sweepValues_ = std::move(values);
  sweepCurrent_ = currentFraction;
  sweepThreshold_ = threshold;
  sweepPending_ = pending;
  update(sweepArea());
}

QRect TransitionCurves::lanesArea() const {
  const int sweepWidth = std::clamp(width() * 3 / 10, 110, 240);
  return {0, 0, width() - sweepWidth, height()};
}

QRect TransitionCurves::sweepArea() const {
  const QRect lanes = lanesArea();
  return {lanes.right() + 1, 0, width() - lanes.width(), height()};
}

double TransitionCurves::timeAt(int x) const {
  if (times_.size() < 2) return 0.0;
  const QRect area = lanesArea();
  const int left = area.left() + kLabelWidth;
  const int plotWidth = std::max(1, area.width() - kLabelWidth - kMargin);
  const double fraction = std::clamp(static_cast<double>(x - left) / plotWidth, 0.0, 1.0);
  return times_.front() + fraction * (times_.back() - times_.front());
}

void TransitionCurves::mousePressEvent(QMouseEvent* event) {
  if (lanesArea().contains(event->pos()) && event->pos().x() > kLabelWidth)
    emit seekRequested(timeAt(event->pos().x()));
}

void TransitionCurves::mouseMoveEvent(QMouseEvent* event) {
  if ((event->buttons() & Qt::LeftButton) != 0 && event->pos().x() > kLabelWidth)
    emit seekRequested(timeAt(event->pos().x()));
}

void TransitionCurves::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(28, 29, 34));
  painter.setRenderHint(QPainter::Antialiasing, true);
  paintLanes(painter, lanesArea());
  paintSweep(painter, sweepArea());
}

void TransitionCurves::paintLanes(QPainter& painter, const QRect& area) {
  const QFontMetrics metrics = painter.fontMetrics();
  const int axisHeight = metrics.height() + 2;
  if (lanes_.empty() || times_.size() < 2) {
    painter.setPen(QColor(160, 160, 170));
    painter.drawText(area, Qt::AlignCenter, tr("No animation"));
    return;
  }
  const double t0 = times_.front();
  const double t1 = times_.back();
  const int left = area.left() + kLabelWidth;
  const int plotWidth = std::max(1, area.width() - kLabelWidth - kMargin);
  auto xOf = [&](double t) { return left + (t - t0) / (t1 - t0) * plotWidth; };
  const int laneCount = static_cast<int>(lanes_.size());
  const int laneHeight = std::max(12, (area.height() - axisHeight - kMargin) / laneCount);

  // Measurement windows and triggers behind every lane.
  const int plotBottom = area.top() + kMargin + laneCount * laneHeight;
  for (const Window& window : windows_) {
    const QRectF shade(QPointF(xOf(window.start), area.top() + kMargin),
                       QPointF(xOf(window.end), plotBottom));
    painter.fillRect(shade, QColor(70, 75, 95));
  }
  for (int k = 0; k < laneCount; ++k) {
    const Lane& lane = lanes_[static_cast<std::size_t>(k)];
    const int top = area.top() + kMargin + k * laneHeight;
    const QRect plot(left, top + 2, plotWidth, laneHeight - 4);
    painter.setPen(QColor(60, 62, 72));
    painter.drawRect(plot);
    const double maximum = maximumOf(lane.values);
    const double scale = maximum > 0.0 ? maximum * 1.1 : 1.0;
    QPainterPath path;
    const std::size_t count = std::min(lane.values.size(), times_.size());
    for (std::size_t i = 0; i < count; ++i) {
      const double v = std::isfinite(lane.values[i]) ? lane.values[i] : 0.0;
      const QPointF point(xOf(times_[i]), plot.bottom() - v / scale * plot.height());
      if (i == 0) {
        path.moveTo(point);
      } else {
        path.lineTo(point);
      }
    }
    painter.setPen(QPen(lane.colour, 1.5));
    painter.drawPath(path);
    // Title and scale inside the lane, over a dark backing so the curve does not hide them.
    const QString label =
        QStringLiteral("%1 · max %2 %3").arg(lane.title, shortNumber(maximum), lane.unit);
    const QRect text = painter.fontMetrics().boundingRect(label).adjusted(-2, 0, 2, 0);
    const QRect backing(plot.left() + 2, plot.top() + 1, text.width(), text.height());
    painter.fillRect(backing, QColor(28, 29, 34, 200));
    painter.setPen(lane.colour);
    painter.drawText(backing, Qt::AlignCenter, label);
  }
  painter.setPen(QPen(QColor(240, 200, 80), 1.0, Qt::DashLine));
  for (double trigger : triggers_)
    painter.drawLine(QPointF(xOf(trigger), area.top() + kMargin),
                     QPointF(xOf(trigger), plotBottom));
  // Time axis.
  painter.setPen(QColor(170, 170, 180));
  const double span = t1 - t0;
  const double step = span > 8.0 ? 2.0 : (span > 3.0 ? 1.0 : 0.5);
  for (double t = std::ceil(t0 / step) * step; t <= t1 + 1e-9; t += step) {
    const double x = xOf(t);
    painter.drawLine(QPointF(x, plotBottom), QPointF(x, plotBottom + 3));
    // The last label carries the unit.
    const QString number = QString::number(t, 'f', step < 1.0 ? 1 : 0);
    painter.drawText(QRectF(x - 30, plotBottom + 2, 60, axisHeight), Qt::AlignHCenter,
                     t + step > t1 + 1e-9 ? number + QStringLiteral(" s") : number);
  }

  // Playhead.
  painter.setPen(QPen(QColor(255, 80, 80), 2.0));
  const double x = xOf(std::clamp(playhead_, t0, t1));
  painter.drawLine(QPointF(x, area.top() + kMargin), QPointF(x, plotBottom));
}

void TransitionCurves::paintSweep(QPainter& painter, const QRect& area) {
  const QFontMetrics metrics = painter.fontMetrics();
  const int line = metrics.height();
  painter.setPen(QColor(200, 200, 210));
  painter.drawText(area.adjusted(6, 2, -4, 0), Qt::AlignTop | Qt::AlignLeft, sweepTitle_);
  const QRect plot = area.adjusted(34, line + 8, -8, -line - 6);
  if (plot.width() < 20 || plot.height() < 20) return;
  painter.setPen(QColor(60, 62, 72));
  painter.drawRect(plot);
  auto xOf = [&](double s) { return plot.left() + s * plot.width(); };
  // The threshold T and the current s.
  painter.setPen(QPen(QColor(150, 150, 160), 1.0, Qt::DashLine));
  painter.drawLine(QPointF(xOf(sweepThreshold_), plot.top()),
                   QPointF(xOf(sweepThreshold_), plot.bottom()));
  painter.drawText(QPointF(xOf(sweepThreshold_) + 2, plot.top() + line), QStringLiteral("T"));
  painter.setPen(QPen(QColor(240, 200, 80), 1.5));
  painter.drawLine(QPointF(xOf(sweepCurrent_), plot.top()),
                   QPointF(xOf(sweepCurrent_), plot.bottom()));
  painter.setPen(QColor(170, 170, 180));
  painter.drawText(QRect(plot.left() - 20, plot.bottom() + 2, plot.width() + 40, line),
                   Qt::AlignHCenter, QStringLiteral("s"));
  painter.drawText(QRect(plot.left() - 10, plot.bottom() + 2, 20, line), Qt::AlignHCenter,
                   QStringLiteral("0"));
  painter.drawText(QRect(plot.right() - 10, plot.bottom() + 2, 20, line), Qt::AlignHCenter,
                   QStringLiteral("1"));
  if (sweepValues_.empty()) {
    painter.drawText(plot, Qt::AlignCenter | Qt::TextWordWrap,
                     sweepPending_ ? tr("sweeping...") : tr("no sweep"));
    return;
  }
  const double maximum = maximumOf(sweepValues_);
  const double scale = maximum > 0.0 ? maximum * 1.1 : 1.0;
  painter.drawText(QRect(area.left(), plot.top() - 2, 32, line), Qt::AlignRight,
                   shortNumber(maximum));
  painter.drawText(QRect(area.left(), plot.bottom() - line + 2, 32, line), Qt::AlignRight,
                   QStringLiteral("0"));
  QPainterPath path;
  const std::size_t count = std::min(sweepValues_.size(), sweepFractions_.size());
  for (std::size_t i = 0; i < count; ++i) {
    const QPointF point(xOf(sweepFractions_[i]),
                        plot.bottom() - sweepValues_[i] / scale * plot.height());
    if (i == 0) {
      path.moveTo(point);
    } else {
      path.lineTo(point);
    }
  }
  painter.setPen(QPen(QColor(120, 200, 255), 1.5));
  painter.drawPath(path);
  painter.setBrush(QColor(120, 200, 255));
  for (std::size_t i = 0; i < count; ++i) {
    painter.drawEllipse(
        QPointF(xOf(sweepFractions_[i]), plot.bottom() - sweepValues_[i] / scale * plot.height()),
        2.0, 2.0);
  }
  painter.setBrush(Qt::NoBrush);
}

}  // namespace segue::app
