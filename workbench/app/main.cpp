// segue-workbench: the Segue GUI.
//   segue-workbench [session or capture ...]
//   segue-workbench --session <file> --screenshot <dir> [--panel <name>]... [--colouring <name>]

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QSurfaceFormat>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <optional>

#include "MainWindow.h"
#include "ScreenshotRunner.h"
#include "capture/CaptureView.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/render/ScenePolyData.h"

int main(int argc, char** argv) {
  // VTK needs its OpenGL context format before any widget exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  // QApplication takes X11 session-management options (-session, --session) out of argv;
  // ours is parsed from the command line as given.
  QStringList arguments;
  for (int k = 0; k < argc; ++k)
    arguments << QString::fromLocal8Bit(argv[k]);
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("Segue"));
  QApplication::setApplicationName(QStringLiteral("segue-workbench"));
  QApplication::setApplicationVersion(QStringLiteral("0.1.0"));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Segue: depth-camera motion workbench"));
  parser.addHelpOption();
  parser.addVersionOption();
  const QCommandLineOption sessionOption(
      QStringLiteral("session"), QStringLiteral("Open this session file."), QStringLiteral("file"));
  const QCommandLineOption screenshotOption(
      QStringLiteral("screenshot"),
      QStringLiteral("Save a PNG of each panel and of the window into <dir> once the session "
                     "is open and its first results are shown, then exit."),
      QStringLiteral("dir"));
  const QCommandLineOption panelOption(
      QStringLiteral("panel"),
      QStringLiteral("With --screenshot: only this panel (repeatable; 'window' for the whole "
                     "window)."),
      QStringLiteral("name"));
  const QCommandLineOption timeoutOption(
      QStringLiteral("timeout"),
      QStringLiteral("With --screenshot: give up after this many seconds (default 600)."),
      QStringLiteral("seconds"), QStringLiteral("600"));
  const QCommandLineOption colouringOption(
      QStringLiteral("colouring"),
      QStringLiteral("Colour the capture views' clouds: person (the default: the segmented "
                     "person over a dim background), depth, distance, uniform or camera (the "
                     "registered colour image)."),
      QStringLiteral("name"));
  parser.addOption(sessionOption);
  parser.addOption(colouringOption);
  parser.addOption(timeoutOption);
  parser.addOption(screenshotOption);
  parser.addOption(panelOption);
  parser.addPositionalArgument(QStringLiteral("paths"),
                               QStringLiteral("Sessions or captures to open."), "[paths...]");
  parser.process(arguments);

  segue::installPluginCaptureOpener();  // open every format the plugins read

  std::optional<segue::render::CloudColouring> colouring;
  if (parser.isSet(colouringOption)) {
    colouring =
        segue::render::cloudColouringFromString(parser.value(colouringOption).toStdString());
    if (!colouring || *colouring == segue::render::CloudColouring::SegmentLabel) {
      std::fprintf(
          stderr,
          "segue-workbench: --colouring expects person, depth, distance, uniform or camera, "
          "got '%s'\n",
          qPrintable(parser.value(colouringOption)));
      return 2;
    }
  }

  const bool screenshot = parser.isSet(screenshotOption);
  segue::app::MainWindow window({.interactive = !screenshot, .restoreLayout = !screenshot});
  if (colouring) {
    window.mainView().setColouring(*colouring);
    window.secondView().setColouring(*colouring);
  }
  QStringList paths = parser.positionalArguments();
  if (parser.isSet(sessionOption)) paths.prepend(parser.value(sessionOption));
  for (const QString& path : paths)
    window.session().open(path.toStdString());
  window.show();

  if (screenshot) {
    bool valid = false;
    const int seconds = parser.value(timeoutOption).toInt(&valid);
    if (!valid) {
      std::fprintf(stderr, "segue-workbench: --timeout expects whole seconds, got '%s'\n",
                   qPrintable(parser.value(timeoutOption)));
      return 2;
    }
    auto* runner =
        new segue::app::ScreenshotRunner(window, QDir(parser.value(screenshotOption)),
                                         parser.values(panelOption), 1000 * std::max(1, seconds));
    QObject::connect(runner, &segue::app::ScreenshotRunner::done, &app,
                     [](int code) { QApplication::exit(code); });
    runner->start();
  }
  return QApplication::exec();
}
