#pragma once
// What the GUI tests share: one QApplication for the test program (created before any test,
// with VTK's OpenGL format), waiting for the event loop to reach a state, and image comparison
// against committed baselines.

#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QStandardPaths>
#include <QSurfaceFormat>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "ReadText.h"

namespace segue::test {

class QtApplicationEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    // Settings written by the window (layout, recent files) go to a test location.
    QStandardPaths::setTestModeEnabled(true);
    static int argc = 1;
    static char name[] = "segue-gui-test";
    static char* argv[] = {name, nullptr};
    app_ = new QApplication(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("SegueTest"));
    QApplication::setApplicationName(QStringLiteral("segue-workbench-test"));
  }
  void TearDown() override {
    delete app_;
    app_ = nullptr;
  }

 private:
  QApplication* app_ = nullptr;
};

// Processes events until `done` holds or `timeoutMs` passes; returns whether it held.
inline bool waitUntil(const std::function<bool()>& done, int timeoutMs = 60000) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (clock.elapsed() > timeoutMs) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 20);
  }
  return true;
}

// Processes events for `ms` milliseconds (lets repaints land).
inline void settleFor(int ms) {
  QElapsedTimer clock;
  clock.start();
  while (clock.elapsed() < ms)
    QApplication::processEvents(QEventLoop::AllEvents, 10);
}

struct ImageDifference {
  double meanAbsolute = 0.0;       // mean over pixels and channels, 0..255
  double fractionDifferent = 0.0;  // pixels with a channel differing by more than 40
  bool sameSize = false;
};

inline ImageDifference compareImages(const QImage& a, const QImage& b) {
  ImageDifference d;
  d.sameSize = a.size() == b.size();
  if (!d.sameSize) return d;
  const QImage x = a.convertToFormat(QImage::Format_RGB32);
  const QImage y = b.convertToFormat(QImage::Format_RGB32);
  double sum = 0.0;
  long long different = 0;
  for (int row = 0; row < x.height(); ++row) {
    const auto* p = reinterpret_cast<const QRgb*>(x.constScanLine(row));
    const auto* q = reinterpret_cast<const QRgb*>(y.constScanLine(row));
    for (int col = 0; col < x.width(); ++col) {
      const int dr = std::abs(qRed(p[col]) - qRed(q[col]));
      const int dg = std::abs(qGreen(p[col]) - qGreen(q[col]));
      const int db = std::abs(qBlue(p[col]) - qBlue(q[col]));
      sum += dr + dg + db;
      if (dr > 40 || dg > 40 || db > 40) ++different;
    }
  }
  const double pixels = static_cast<double>(x.width()) * x.height();
  d.meanAbsolute = sum / (3.0 * pixels);
  d.fractionDifferent = static_cast<double>(different) / pixels;
  return d;
}

// True when SEGUE_UPDATE_BASELINES is set: screenshot tests then write their baselines.
inline bool updatingBaselines() {
  const char* value = std::getenv("SEGUE_UPDATE_BASELINES");
  return value != nullptr && value[0] != '\0' && std::string(value) != "0";
}

}  // namespace segue::test
