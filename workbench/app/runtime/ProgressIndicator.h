#pragma once
// A progress bar that repaints with the next paint of its window. QProgressBar::setValue
// repaints at once, and in a window holding OpenGL views an immediate repaint composites the
// whole window (tens of milliseconds under software OpenGL) for every progress report.

#include <QWidget>

namespace segue::app {

class ProgressIndicator final : public QWidget {
 public:
  explicit ProgressIndicator(QWidget* parent = nullptr);

  // Progress in 0..1000; out-of-range values are clamped.
  void setValue(int value);
  int value() const { return value_; }
  void setTextVisible(bool visible);

  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  int value_ = 0;
  bool textVisible_ = true;
};

}  // namespace segue::app
