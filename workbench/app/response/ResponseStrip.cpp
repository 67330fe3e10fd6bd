#include "response/ResponseStrip.h"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

#include "segue/render/ColorMap.h"

namespace segue::app {
namespace {

QColor gestureColour(int gesture) {
  const render::Rgb c = render::categoricalColour(gesture);
  return {c.r, c.g, c.b};
}

}  // namespace

ResponseStrip::ResponseStrip(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(80);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void ResponseStrip::setGestures(std::vector<QString> names, double fireLead) {
  names_ = std::move(names);
  fireLead_ = fireLead;
  update();
}

void ResponseStrip::setData(const std::vector<double>* times, const std::vector<float>* leads,
                            std::vector<Event> events, std::vector<std::pair<double, int>> tagged,
                            double now) {
  times_ = times;
  leads_ = leads;
  events_ = std::move(events);
  tagged_ = std::move(tagged);
  now_ = now;
  update();
}

void ResponseStrip::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), palette().base());
  const QFontMetrics metrics(font());
  const int labelHeight = metrics.height();
  // Lanes: events on top, the curves, the tagged truth below, the time axis.
  const QRectF plot(44.0, labelHeight + 4.0, std::max(10, width() - 52),
                    std::max(10, height() - 3 * labelHeight - 12));
  const double start = std::max(0.0, now_ - window_);
  const auto x = [&](double t) { return plot.left() + (t - start) / window_ * plot.width(); };
  const auto y = [&](double lead) {
    return plot.bottom() - std::clamp(lead, 0.0, 1.0) * plot.height();
  };
  painter.setPen(palette().mid().color());
  painter.drawRect(plot);
  painter.setPen(palette().text().color());
  painter.drawText(QRectF(0, plot.top() - labelHeight / 2.0, 40, labelHeight),
                   Qt::AlignRight | Qt::AlignVCenter, tr("1"));
  painter.drawText(QRectF(0, plot.bottom() - labelHeight / 2.0, 40, labelHeight),
                   Qt::AlignRight | Qt::AlignVCenter, tr("0"));
  painter.save();
  painter.translate(10, plot.center().y());
  painter.rotate(-90);
  painter.drawText(QRectF(-plot.height() / 2, -8, plot.height(), 16), Qt::AlignCenter, tr("lead"));
  painter.restore();
  // Where a gesture may fire: its lead over the runner-up at least 1 - margin.
  QPen dashed(palette().text().color(), 1, Qt::DashLine);
  painter.setPen(dashed);
  painter.drawLine(QPointF(plot.left(), y(fireLead_)), QPointF(plot.right(), y(fireLead_)));

  const int gestures = static_cast<int>(names_.size());
  if (times_ != nullptr && leads_ != nullptr && gestures > 0) {
    const auto first = static_cast<std::size_t>(
        std::lower_bound(times_->begin(), times_->end(), start) - times_->begin());
    for (int g = 0; g < gestures; ++g) {
      QPainterPath path;
      bool open = false;
      for (std::size_t f = first; f < times_->size(); ++f) {
        const float lead =
            (*leads_)[f * static_cast<std::size_t>(gestures) + static_cast<std::size_t>(g)];
        if (std::isnan(lead)) {
          open = false;
          continue;
        }
        const QPointF point(x((*times_)[f]), y(lead));
        if (open) {
          path.lineTo(point);
        } else {
          path.moveTo(point);
          open = true;
        }
      }
      painter.setPen(QPen(gestureColour(g), 1.5));
      painter.drawPath(path);
    }
  }
  for (const Event& event : events_) {
    if (event.time < start) continue;
    const double at = x(event.time);
    painter.setPen(QPen(gestureColour(event.gesture), 2));
    painter.drawLine(QPointF(at, plot.top()), QPointF(at, plot.bottom()));
    const QString name = event.gesture >= 0 && event.gesture < gestures
                             ? names_[static_cast<std::size_t>(event.gesture)]
                             : tr("key");
    painter.drawText(QPointF(at + 2, plot.top() - 3), name);
  }
  // The tagged truth under the plot.
  painter.setPen(Qt::NoPen);
  painter.setBrush(palette().mid());
  for (const auto& [time, gesture] : tagged_) {
    if (time < start || time > now_) continue;
    const double at = x(time);
    const QPointF triangle[3] = {
        {at, plot.bottom() + 2}, {at - 5, plot.bottom() + 10}, {at + 5, plot.bottom() + 10}};
    painter.drawPolygon(triangle, 3);
  }
  painter.setPen(palette().text().color());
  painter.drawText(QRectF(plot.left(), plot.bottom() + 10, plot.width(), labelHeight),
                   Qt::AlignLeft | Qt::AlignVCenter,
                   tr("%1 s   (grey marks: tagged actions)").arg(start, 0, 'f', 1));
  painter.drawText(QRectF(plot.left(), plot.bottom() + 10, plot.width(), labelHeight),
                   Qt::AlignRight | Qt::AlignVCenter, tr("%1 s").arg(start + window_, 0, 'f', 1));
  // Legend: gesture names in their colours along the bottom.
  double legendX = plot.left();
  const double legendY = height() - 4.0;
  for (int g = 0; g < gestures; ++g) {
    painter.setPen(gestureColour(g));
    const QString name = names_[static_cast<std::size_t>(g)];
    painter.drawText(QPointF(legendX, legendY), name);
    legendX += metrics.horizontalAdvance(name) + 10;
  }
}

}  // namespace segue::app
