#include "capture/ColourLegend.h"

#include <QFontMetrics>
#include <QLinearGradient>
#include <QPainter>

#include <algorithm>

namespace segue::app {

namespace {

constexpr int kPadding = 5;
constexpr int kRampWidth = 110;
constexpr int kRampHeight = 10;
constexpr int kSwatch = 10;

}  // namespace

ColourLegend::ColourLegend(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_TransparentForMouseEvents);  // the view underneath keeps its mouse
  QFont small = font();
  small.setPointSizeF(small.pointSizeF() * 0.85);
  setFont(small);
  hide();
}

void ColourLegend::setKey(ColourKey key) {
  if (key == key_) return;
  key_ = std::move(key);
  setToolTip(key_.footer);
  resize(sizeHint());
  update();
}

QSize ColourLegend::sizeHint() const {
  const QFontMetrics metrics(font());
  const int line = metrics.height();
  int width = std::max(kRampWidth, metrics.horizontalAdvance(key_.title));
  int height = line + 2 + kRampHeight + 1 + line;  // title, ramp, its labels
  if (key_.swatch.isValid()) {
    width = std::max(width, kSwatch + 4 + metrics.horizontalAdvance(key_.swatchLabel));
    height += line + 2;
  }
  if (!key_.footer.isEmpty()) {
    width = std::max(width, metrics.horizontalAdvance(key_.footer));
    height += line;
  }
  return {width + 2 * kPadding, height + 2 * kPadding};
}

void ColourLegend::paintEvent(QPaintEvent*) {
  if (key_.ramp.empty()) return;
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing, false);
  painter.fillRect(rect(), QColor(20, 20, 26, 200));
  const QFontMetrics metrics(font());
  const int line = metrics.height();
  const int left = kPadding;
  const int right = width() - kPadding;
  int y = kPadding;
  painter.setPen(QColor(235, 235, 235));
  painter.drawText(QRect(left, y, right - left, line), Qt::AlignLeft | Qt::AlignVCenter,
                   key_.title);
  y += line + 2;
  const QRect ramp(left, y, kRampWidth, kRampHeight);
  QLinearGradient gradient(ramp.topLeft(), ramp.topRight());
  const auto stops = static_cast<double>(std::max<std::size_t>(1, key_.ramp.size() - 1));
  for (std::size_t k = 0; k < key_.ramp.size(); ++k) {
    gradient.setColorAt(static_cast<double>(k) / stops, key_.ramp[k]);
  }
  painter.fillRect(ramp, gradient);
  painter.setPen(QColor(150, 150, 150));
  painter.drawRect(ramp.adjusted(0, 0, -1, -1));
  y += kRampHeight + 1;
  painter.setPen(QColor(235, 235, 235));
  painter.drawText(QRect(left, y, kRampWidth, line), Qt::AlignLeft | Qt::AlignVCenter, key_.low);
  painter.drawText(QRect(left, y, kRampWidth, line), Qt::AlignRight | Qt::AlignVCenter, key_.high);
  y += line;
  if (key_.swatch.isValid()) {
    y += 2;
    const QRect swatch(left, y + (line - kSwatch) / 2, kSwatch, kSwatch);
    painter.fillRect(swatch, key_.swatch);
    painter.setPen(QColor(150, 150, 150));
    painter.drawRect(swatch.adjusted(0, 0, -1, -1));
    painter.setPen(QColor(235, 235, 235));
    painter.drawText(QRect(left + kSwatch + 4, y, right - left - kSwatch - 4, line),
                     Qt::AlignLeft | Qt::AlignVCenter, key_.swatchLabel);
    y += line;
  }
  if (!key_.footer.isEmpty()) {
    painter.setPen(QColor(200, 200, 200));
    painter.drawText(QRect(left, y, right - left, line), Qt::AlignLeft | Qt::AlignVCenter,
                     key_.footer);
  }
}

}  // namespace segue::app
