#include "capture/TimelineStrips.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

#include "segue/render/Palette.h"

namespace segue::app {

namespace {
constexpr int kNameWidth = 130;
constexpr int kStripHeight = 34;
constexpr int kGap = 4;

// A FrameStatus (as its byte) in the frame-state palette.
QColor statusColour(std::uint8_t status) {
  const render::Rgb c = render::frameStateColour(static_cast<FrameStatus>(status));
  return {c.r, c.g, c.b};
}
}  // namespace

TimelineStrips::TimelineStrips(QWidget* parent) : QWidget(parent) {
  setMouseTracking(false);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
}

QSize TimelineStrips::sizeHint() const {
  const int n = std::max(1, stripCount());
  return {600, n * (kStripHeight + kGap) + kGap + 40};  // the legend: up to two lines
}
QSize TimelineStrips::minimumSizeHint() const {
  return {200, kStripHeight + 2 * kGap};
}

void TimelineStrips::setStrips(std::vector<StripData> strips) {
  strips_ = std::move(strips);
  updateGeometry();
  update();
}

void TimelineStrips::setStatuses(int strip, std::vector<std::uint8_t> statuses,
                                 std::vector<double> fit, double threshold) {
  if (strip < 0 || strip >= stripCount()) return;
  StripData& entry = strips_[static_cast<std::size_t>(strip)];
  entry.statuses = std::move(statuses);
  entry.fit = std::move(fit);
  entry.fitThreshold = threshold;
  update();
}

void TimelineStrips::setPlayhead(int strip, std::int64_t frame) {
  if (strip == playheadStrip_ && frame == playheadFrame_) return;
  playheadStrip_ = strip;
  playheadFrame_ = frame;
  update();
}

void TimelineStrips::setSelection(int strip, std::int64_t first, std::int64_t last) {
  selectionStrip_ = strip;
  selectionFirst_ = first;
  selectionLast_ = last;
  update();
}

QRect TimelineStrips::stripRect(int index) const {
  return {kNameWidth, kGap + index * (kStripHeight + kGap), std::max(10, width() - kNameWidth - 8),
          kStripHeight};
}

double TimelineStrips::cellLeft(const QRect& rect, std::int64_t frame, std::int64_t frames) const {
  return rect.left() + static_cast<double>(frame) * rect.width() /
                           static_cast<double>(std::max<std::int64_t>(1, frames));
}

double TimelineStrips::cellCentre(const QRect& rect, std::int64_t frame,
                                  std::int64_t frames) const {
  return (cellLeft(rect, frame, frames) + cellLeft(rect, frame + 1, frames)) / 2.0;
}

std::int64_t TimelineStrips::frameAt(const QRect& rect, int x, std::int64_t frames) const {
  const double t = (x - rect.left()) / static_cast<double>(rect.width());
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(t * frames)), 0,
                                  std::max<std::int64_t>(0, frames - 1));
}

std::pair<int, std::int64_t> TimelineStrips::hit(QPoint position) const {
  for (int k = 0; k < stripCount(); ++k) {
    const QRect rect = stripRect(k);
    if (position.y() < rect.top() - kGap / 2 || position.y() > rect.bottom() + kGap / 2) continue;
    return {k, frameAt(rect, position.x(), strips_[static_cast<std::size_t>(k)].frames)};
  }
  return {-1, 0};
}

void TimelineStrips::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().base());
  for (int k = 0; k < stripCount(); ++k) {
    const StripData& entry = strips_[static_cast<std::size_t>(k)];
    const QRect rect = stripRect(k);
    painter.setPen(palette().text().color());
    painter.drawText(QRect(4, rect.top(), kNameWidth - 8, rect.height()),
                     Qt::AlignVCenter | Qt::AlignLeft, entry.name);
    painter.fillRect(rect, QColor(60, 62, 70));
    if (entry.frames <= 0) continue;
    // Bottom band: per-frame status (or the labelled segments while there is none).
    const QRect band(rect.left(), rect.bottom() - 9, rect.width(), 10);
    if (!entry.statuses.empty()) {
      const auto n = static_cast<std::int64_t>(entry.statuses.size());
      for (std::int64_t f = 0; f < n;) {
        std::int64_t g = f;
        while (g + 1 < n && entry.statuses[static_cast<std::size_t>(g + 1)] ==
                                entry.statuses[static_cast<std::size_t>(f)]) {
          ++g;
        }
        const double x0 = cellLeft(rect, f, entry.frames);
        const double x1 = cellLeft(rect, g + 1, entry.frames);
        painter.fillRect(QRectF(x0, band.top(), std::max(1.0, x1 - x0), band.height()),
                         statusColour(entry.statuses[static_cast<std::size_t>(f)]));
        f = g + 1;
      }
    }
    for (std::size_t s = 0; s < entry.segments.size(); ++s) {
      const auto& span = entry.segments[s];
      const double x0 = cellLeft(rect, span.first, entry.frames);
      const double x1 = cellLeft(rect, span.last + 1, entry.frames);
      const QRectF box(x0, rect.top() + 2, std::max(2.0, x1 - x0), 12);
      painter.fillRect(box, QColor::fromHsv(static_cast<int>((s * 47) % 360), 110, 200));
      painter.setPen(Qt::black);
      painter.drawText(box.adjusted(2, 0, 0, 0), Qt::AlignVCenter | Qt::AlignLeft, span.label);
    }
    painter.setPen(QPen(QColor(240, 240, 240), 1));
    for (const std::int64_t m : entry.markers) {
      const double x = cellCentre(rect, m, entry.frames);
      painter.drawLine(QPointF(x, rect.top()), QPointF(x, rect.top() + 6));
    }
    // Fit accuracy as a curve over the strip, threshold dashed: where the sensor failed.
    if (!entry.fit.empty()) {
      double top = entry.fitThreshold * 2.5;
      const QRectF area(rect.left(), rect.top() + 1, rect.width(), rect.height() - 12);
      auto yOf = [&](double d) { return area.bottom() - std::min(d / top, 1.0) * area.height(); };
      QPainterPath path;
      bool drawing = false;
      for (std::size_t f = 0; f < entry.fit.size(); ++f) {
        const double d = entry.fit[f];
        if (!std::isfinite(d)) {
          drawing = false;
          continue;
        }
        const QPointF p(cellCentre(rect, static_cast<std::int64_t>(f), entry.frames), yOf(d));
        if (drawing)
          path.lineTo(p);
        else
          path.moveTo(p);
        drawing = true;
      }
      painter.setPen(QPen(QColor(250, 250, 250), 1));
      painter.drawPath(path);
      painter.setPen(QPen(QColor(250, 120, 120), 1, Qt::DashLine));
      painter.drawLine(QPointF(area.left(), yOf(entry.fitThreshold)),
                       QPointF(area.right(), yOf(entry.fitThreshold)));
    }
    if (k == selectionStrip_) {  // the range to save: shaded, with its ends drawn
      const double x0 = cellLeft(rect, selectionFirst_, entry.frames);
      const double x1 = cellLeft(rect, selectionLast_ + 1, entry.frames);
      painter.fillRect(QRectF(x0, rect.top(), std::max(2.0, x1 - x0), rect.height()),
                       QColor(90, 160, 255, 90));
      painter.setPen(QPen(QColor(120, 190, 255), 2));
      painter.drawLine(QPointF(x0, rect.top() - 2), QPointF(x0, rect.bottom() + 2));
      painter.drawLine(QPointF(x1, rect.top() - 2), QPointF(x1, rect.bottom() + 2));
    }
    if (k == playheadStrip_) {  // drawn last: above the bands
      const double x = cellCentre(rect, playheadFrame_, entry.frames);
      painter.setPen(QPen(QColor(255, 230, 0), 2));
      painter.drawLine(QPointF(x, rect.top() - 2), QPointF(x, rect.bottom() + 2));
    }
  }
  paintLegend(painter);
}

void TimelineStrips::paintLegend(QPainter& painter) {
  const bool anyStatus = std::any_of(strips_.begin(), strips_.end(), [](const StripData& strip) {
    return !strip.statuses.empty();
  });
  if (!anyStatus) return;
  int y = kGap + stripCount() * (kStripHeight + kGap) + 4;
  int x = kNameWidth;
  painter.setPen(palette().text().color());
  const QFontMetrics metrics = painter.fontMetrics();
  // An entry that would run off the right edge starts a new line.
  const auto place = [&](int entryWidth) {
    if (x > kNameWidth && x + entryWidth > width() - 4) {
      x = kNameWidth;
      y += metrics.height() + 4;
    }
  };
  // "refined" only where refinement ran.
  const bool anyRefined = std::any_of(strips_.begin(), strips_.end(), [](const StripData& strip) {
    return std::find(strip.statuses.begin(), strip.statuses.end(),
                     static_cast<std::uint8_t>(FrameStatus::Refined)) != strip.statuses.end();
  });
  const char* names[] = {"valid", "exemplar", "re-estimated", "rejected", "refined"};
  for (std::uint8_t k = 0; k < (anyRefined ? 5 : 4); ++k) {
    const QString label = tr(names[k]);
    place(14 + metrics.horizontalAdvance(label));
    // Outlined: the exemplar's white would vanish on a light window.
    painter.setPen(QColor(110, 110, 110));
    painter.setBrush(statusColour(k));
    painter.drawRect(QRect(x, y + 3, 10, 10));
    painter.setPen(palette().text().color());
    painter.drawText(QPoint(x + 14, y + 12), label);
    x += 14 + metrics.horizontalAdvance(label) + 16;
  }
  painter.setBrush(Qt::NoBrush);
  const QString fit = tr("sensor fit accuracy (threshold dashed)");
  place(20 + metrics.horizontalAdvance(fit));
  painter.setPen(QPen(QColor(120, 120, 120), 1));
  painter.drawLine(QPoint(x, y + 8), QPoint(x + 16, y + 8));
  painter.setPen(palette().text().color());
  painter.drawText(QPoint(x + 20, y + 12), fit);
}

void TimelineStrips::mousePressEvent(QMouseEvent* event) {
  const auto [strip, frame] = hit(event->pos());
  dragStrip_ = strip;
  if (strip >= 0) emit frameClicked(strip, frame);
}

void TimelineStrips::mouseMoveEvent(QMouseEvent* event) {
  if (dragStrip_ < 0 || !(event->buttons() & Qt::LeftButton)) return;
  const std::int64_t frames = strips_[static_cast<std::size_t>(dragStrip_)].frames;
  emit frameClicked(dragStrip_, frameAt(stripRect(dragStrip_), event->pos().x(), frames));
}

}  // namespace segue::app
