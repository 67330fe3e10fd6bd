// The longest event-loop stall of the workbench while it recomputes: a 5 ms timer on the GUI
// thread records the largest gap between its ticks while a parameter change reruns
// re-estimation and the similarity view (everything that depends on the threshold or the
// window). Needs an X display: run it through tests/support/run-with-display.sh.
//
//   bench_event_loop_stall [session file]   (default: the gymnastics sample session when
//                                            generated, else the GUI tests' synthetic one)

#include <benchmark/benchmark.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "MainWindow.h"
#include "SyntheticSession.h"

namespace {

std::filesystem::path sessionFile;

bool waitSettled(segue::app::MainWindow& window, int timeoutMs) {
  QElapsedTimer clock;
  clock.start();
  while (!window.settled() || window.session().captureCount() == 0) {
    if (clock.elapsed() > timeoutMs) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  return true;
}

void BM_RecomputeStall(benchmark::State& state) {
  segue::app::MainWindow window({.interactive = false, .restoreLayout = false});
  window.resize(1280, 900);
  window.show();
  window.session().openSession(sessionFile);
  if (!waitSettled(window, 3600000)) {
    state.SkipWithError("the session did not open and settle");
    return;
  }
  double worstMs = 0.0;
  double totalSeconds = 0.0;
  bool low = false;
  for (auto _ : state) {
    // Alternate two values so every iteration is a real change.
    low = !low;
    window.parameters().setValue(QStringLiteral("fit.threshold"), low ? 0.09 : 0.11);
    window.parameters().setValue(QStringLiteral("similarity.window"), low ? 6 : 5);
    QElapsedTimer clock;
    clock.start();
    QElapsedTimer sinceTick;
    sinceTick.start();
    double longest = 0.0;
    QTimer ticker;
    ticker.setInterval(5);
    QObject::connect(&ticker, &QTimer::timeout, [&] {
      longest = std::max(longest, static_cast<double>(sinceTick.nsecsElapsed()) / 1e6);
      sinceTick.restart();
    });
    ticker.start();
    // The debounced jobs start within a second; wait for them to start, then to finish.
    while (clock.elapsed() < 1000 || !window.settled()) {
      QApplication::processEvents(QEventLoop::AllEvents, 5);
    }
    ticker.stop();
    worstMs = std::max(worstMs, longest);
    totalSeconds += static_cast<double>(clock.nsecsElapsed()) / 1e9;
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
  }
  state.counters["longest_stall_ms"] = worstMs;
  state.counters["recompute_s"] = totalSeconds / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RecomputeStall)->UseManualTime()->Iterations(5)->Unit(benchmark::kSecond);

}  // namespace

// With SEGUE_TRACE_EVENTS=1, every event delivery that holds the GUI thread for more than 25 ms
// is printed with its receiver, to find what a stall is made of.
class TracingApplication final : public QApplication {
 public:
  using QApplication::QApplication;
  bool notify(QObject* receiver, QEvent* event) override {
    if (!trace_) return QApplication::notify(receiver, event);
    // Named before delivery: the event may delete its receiver (DeferredDelete).
    const int type = event->type();
    const QString name = QString::fromLatin1(receiver->metaObject()->className()) +
                         QStringLiteral(" '") + receiver->objectName() + QStringLiteral("'");
    QElapsedTimer clock;
    clock.start();
    const bool handled = QApplication::notify(receiver, event);
    const qint64 ms = clock.elapsed();
    if (ms > 25) {
      std::fprintf(stderr, "event %d to %s took %lld ms\n", type, qPrintable(name),
                   static_cast<long long>(ms));
    }
    return handled;
  }

 private:
  bool trace_ = qEnvironmentVariableIsSet("SEGUE_TRACE_EVENTS");
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  TracingApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("SegueBenchmark"));
  benchmark::Initialize(&argc, argv);
  if (argc > 1) {
    sessionFile = argv[1];
  } else {
    const std::filesystem::path sample =
        std::filesystem::path(SEGUE_SAMPLE_SESSIONS_DIR) / "gymnastics" / "session.segue.json";
    // The sample session once the build has generated its captures (it opens completely).
    if (segue::readSession(sample).isOk()) {
      sessionFile = sample;
    } else {
      auto written = segue::test::cachedSyntheticSession(
          "workbench", {{.motion = "stretching_arms", .seconds = 2.0, .seed = 3},
                        {.motion = "swinging_arms", .seconds = 1.5, .seed = 4}});
      if (!written) {
        std::fprintf(stderr, "%s\n", written.status().describe().c_str());
        return 1;
      }
      sessionFile = *written;
    }
  }
  std::printf("session: %s\n", sessionFile.c_str());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
