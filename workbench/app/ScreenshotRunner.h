#pragma once
// The headless screenshot mode: once the window has settled (session read, first results
// computed, views drawn) it saves a PNG of each panel and of the whole window, then quits.
// Used for the README's pictures and for the screenshot tests.

#include <QDir>
#include <QElapsedTimer>
#include <QImage>
#include <QObject>
#include <QStringList>
#include <QTimer>

namespace segue::app {

class MainWindow;

// The widget as shown on screen, OpenGL views included (QWidget::grab() alone leaves GL
// children blank on some platforms, so their framebuffers are painted over it, and then the
// widgets that float over them, marked with this property set to true).
inline constexpr const char* kOverOpenGlProperty = "segueOverOpenGl";
QImage grabPanel(QWidget& widget);

class ScreenshotRunner : public QObject {
  Q_OBJECT

 public:
  // `panels` empty: every panel. Gives up after `timeoutMs` (exit code 2).
  ScreenshotRunner(MainWindow& window, QDir folder, QStringList panels, int timeoutMs = 600000);

  void start();

 signals:
  void done(int exitCode);

 private:
  void poll();
  int capture();
  void settle();

  MainWindow& window_;
  QDir folder_;
  QStringList panels_;
  int timeoutMs_;
  int settledPolls_ = 0;
  QTimer timer_;
  QElapsedTimer clock_;
};

}  // namespace segue::app
