#include "ScreenshotRunner.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QOpenGLWidget>
#include <QPainter>
#include <QWidget>

#include <cstdio>

#include "MainWindow.h"

namespace segue::app {

QImage grabPanel(QWidget& widget) {
  QImage image = widget.grab().toImage().convertToFormat(QImage::Format_RGB32);
  QPainter painter(&image);
  const qreal scale = image.width() / static_cast<qreal>(std::max(1, widget.width()));
  for (QOpenGLWidget* gl : widget.findChildren<QOpenGLWidget*>()) {
    if (!gl->isVisible()) continue;
    const QPoint at = gl->mapTo(&widget, QPoint(0, 0));
    const QImage frame = gl->grabFramebuffer();
    painter.drawImage(
        QRectF(at.x() * scale, at.y() * scale, gl->width() * scale, gl->height() * scale), frame);
  }
  // Widgets drawn over a 3D view (the colour inset) go back on top of its frame.
  for (QWidget* overlay : widget.findChildren<QWidget*>()) {
    if (!overlay->isVisible() || !overlay->property(kOverOpenGlProperty).toBool()) continue;
    const QPoint at = overlay->mapTo(&widget, QPoint(0, 0));
    painter.drawImage(
        QRectF(at.x() * scale, at.y() * scale, overlay->width() * scale, overlay->height() * scale),
        overlay->grab().toImage());
  }
  return image;
}

ScreenshotRunner::ScreenshotRunner(MainWindow& window, QDir folder, QStringList panels,
                                   int timeoutMs)
    : QObject(&window),
      window_(window),
      folder_(std::move(folder)),
      panels_(std::move(panels)),
      timeoutMs_(timeoutMs) {
  timer_.setInterval(100);
  connect(&timer_, &QTimer::timeout, this, &ScreenshotRunner::poll);
}

void ScreenshotRunner::start() {
  clock_.start();
  timer_.start();
}

void ScreenshotRunner::poll() {
  if (clock_.elapsed() > timeoutMs_) {
    timer_.stop();
    std::fprintf(stderr, "segue-workbench: the window did not settle within %d s\n",
                 timeoutMs_ / 1000);
    emit done(2);
    return;
  }
  // Settled for several polls in a row: results that arrive one after another (a frame, then
  // the analysis it triggers) have all landed.
  settledPolls_ = window_.settled() ? settledPolls_ + 1 : 0;
  if (settledPolls_ < 5) return;
  timer_.stop();
  emit done(capture());
}

void ScreenshotRunner::settle() {
  // Let the raised dock lay out and its VTK views render before grabbing.
  QElapsedTimer clock;
  clock.start();
  while (clock.elapsed() < 300)
    QApplication::processEvents(QEventLoop::AllEvents, 20);
}

int ScreenshotRunner::capture() {
  if (!folder_.mkpath(QStringLiteral("."))) {
    std::fprintf(stderr, "segue-workbench: cannot create %s\n", qPrintable(folder_.path()));
    return 1;
  }
  int failures = 0;
  for (const QString& name : panels_) {
    if (window_.panel(name) == nullptr) {
      std::fprintf(stderr, "segue-workbench: no panel named '%s'\n", qPrintable(name));
      ++failures;
    }
  }
  for (const auto& [name, widget] : window_.panels()) {
    if (!panels_.isEmpty() && !panels_.contains(name)) continue;
    const QString file = folder_.filePath(name + QStringLiteral(".png"));
    window_.showPanel(name);  // a tabbed panel is drawn only when it is the front tab
    settle();
    if (!grabPanel(*widget).save(file)) {
      std::fprintf(stderr, "segue-workbench: cannot write %s\n", qPrintable(file));
      ++failures;
    }
  }
  if (panels_.isEmpty() || panels_.contains(QStringLiteral("window"))) {
    window_.showPanel(QStringLiteral("plots"));  // the default front tab
    settle();
    const QString file = folder_.filePath(QStringLiteral("window.png"));
    if (!grabPanel(window_).save(file)) {
      std::fprintf(stderr, "segue-workbench: cannot write %s\n", qPrintable(file));
      ++failures;
    }
  }
  if (!window_.lastError().isEmpty()) ++failures;
  return failures == 0 ? 0 : 1;
}

}  // namespace segue::app
