#include "runtime/ProgressIndicator.h"

#include <QProgressBar>
#include <QStyleOptionProgressBar>
#include <QStylePainter>

#include <algorithm>

namespace segue::app {

ProgressIndicator::ProgressIndicator(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
}

void ProgressIndicator::setValue(int value) {
  value = std::clamp(value, 0, 1000);
  if (value == value_) return;
  value_ = value;
  update();
}

void ProgressIndicator::setTextVisible(bool visible) {
  textVisible_ = visible;
  update();
}

QSize ProgressIndicator::sizeHint() const {
  // The size QProgressBar would ask for, so layouts look the same.
  QProgressBar reference;
  reference.setTextVisible(textVisible_);
  return reference.sizeHint();
}

QSize ProgressIndicator::minimumSizeHint() const {
  return {40, sizeHint().height()};
}

void ProgressIndicator::paintEvent(QPaintEvent* /*event*/) {
  QStylePainter painter(this);
  QStyleOptionProgressBar option;
  option.initFrom(this);
  option.minimum = 0;
  option.maximum = 1000;
  option.progress = value_;
  option.textVisible = textVisible_;
  option.text = QStringLiteral("%1%").arg(value_ / 10);
  option.textAlignment = Qt::AlignCenter;
  painter.drawControl(QStyle::CE_ProgressBar, option);
}

}  // namespace segue::app
