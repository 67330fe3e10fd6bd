#include "runtime/JobSlot.h"

#include <QElapsedTimer>
#include <QMetaObject>
#include <QThreadPool>
#include <QtConcurrent/QtConcurrentRun>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <new>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "runtime/GuiTaskQueue.h"

namespace segue::app {

struct JobSlot::Shared {
  // Two threads: a superseded job may still be winding down while its successor starts.
  QThreadPool pool;
};

namespace {

// Posts at most one progress update per interval from whichever worker thread reports.
struct ProgressThrottle {
  std::atomic<std::int64_t> lastPostNs{0};
  static std::int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  bool admit(double fraction) {
    const std::int64_t now = nowNs();
    std::int64_t last = lastPostNs.load(std::memory_order_relaxed);
    if (fraction < 1.0 && now - last < 100'000'000) return false;
    return lastPostNs.compare_exchange_strong(last, now, std::memory_order_relaxed);
  }
};

// Workers run at a lower priority than the GUI thread (nice 10 on Linux, per thread; OpenMP
// teams started from a worker inherit it): on a 2-core machine with both cores busy, the GUI
// thread's renders and input handling then get the CPU first instead of sharing it evenly.
void lowerThisWorkerThread() {
#ifdef __linux__
  thread_local bool lowered = false;
  if (lowered) return;
  lowered = true;
  constexpr int kWorkerNice = 10;
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kWorkerNice);
#endif
}

}  // namespace

JobSlot::JobSlot(QString name, QObject* parent)
    : QObject(parent), name_(std::move(name)), shared_(std::make_shared<Shared>()) {
  shared_->pool.setMaxThreadCount(2);
}

JobSlot::~JobSlot() {
  current_.cancel();
  shared_->pool.waitForDone();
}

void JobSlot::cancel() {
  if (running_ == 0) return;
  current_.cancel();
}

void JobSlot::start(Work work) {
  current_.cancel();
  current_ = CancellationToken();
  const std::uint64_t generation = ++generation_;
  ++running_;
  emit started(name_);
  const CancellationToken token = current_;
  auto throttle = std::make_shared<ProgressThrottle>();
  ProgressSink sink = [this, generation, throttle](double fraction, std::string_view message) {
    if (!throttle->admit(fraction)) return;
    const QString text = QString::fromUtf8(message.data(), static_cast<int>(message.size()));
    QMetaObject::invokeMethod(
        this,
        [this, generation, fraction, text] {
          if (generation == generation_) emit progress(fraction, text);
        },
        Qt::QueuedConnection);
  };
  (void)QtConcurrent::run(&shared_->pool, [this, work = std::move(work), token, generation,
                                           sink = std::move(sink)] {
    lowerThisWorkerThread();
    const ProgressReporter reporter(sink, token);
    // A job that meets an exception (memory that cannot be had, a library's error) fails
    // alone: the window says why and stays usable.
    std::function<void()> deliver;
    QString failure;
    try {
      deliver = work(reporter);
    } catch (const std::bad_alloc&) {
      failure = tr("out of memory: the work is larger than this machine can hold");
    } catch (const std::exception& error) {
      failure = tr("internal error: %1").arg(QString::fromUtf8(error.what()));
    }

    // Results are applied through the GUI task queue, one per turn of the event loop.
    QMetaObject::invokeMethod(
        this,
        [this, deliver = std::move(deliver), failure, token, generation]() mutable {
          GuiTaskQueue::instance().enqueue(this, [this, deliver = std::move(deliver), failure,
                                                  token, generation] {
            --running_;
            if (token.isCancelled() || generation != generation_) {
              emit cancelled(name_);
              return;
            }
            if (!failure.isEmpty()) {
              emit failed(name_, failure);
              return;
            }
            QElapsedTimer clock;
            clock.start();
            if (deliver) deliver();
            emit finished(name_);
            // SEGUE_TRACE_GUI=1: name the results that hold the GUI thread up.
            static const bool trace = qEnvironmentVariableIsSet("SEGUE_TRACE_GUI");
            if (trace && clock.elapsed() > 30) {
              std::fprintf(stderr, "segue-workbench: '%s' result took %lld ms on the GUI thread\n",
                           qPrintable(name_), static_cast<long long>(clock.elapsed()));
            }
          });
        },
        Qt::QueuedConnection);
  });
}

}  // namespace segue::app
