// Background jobs: the work runs on another thread while the GUI thread's event loop keeps
// running, results come back on the GUI thread, and a newer job supersedes an older one.
#include "runtime/JobSlot.h"

#include <gtest/gtest.h>

#include <QThread>
#include <QTimer>

#include <atomic>
#include <chrono>
#include <new>
#include <thread>

#include "AppTestSupport.h"

namespace segue::app {
namespace {

using test::waitUntil;

// Busy work of about `ms` milliseconds that polls for cancellation, as core algorithms do.
bool spin(int ms, const ProgressReporter& progress) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  volatile double sink = 0.0;
  while (std::chrono::steady_clock::now() < end) {
    for (int k = 0; k < 10000; ++k)
      sink = sink + k * 1e-9;
    if (progress.cancelled()) return false;
  }
  return true;
}

TEST(JobSlot, ALongJobRunsOffTheGuiThreadWhileTheEventLoopKeepsRunning) {
  JobSlot slot(QStringLiteral("long"));
  std::atomic<QThread*> workerThread{nullptr};
  bool delivered = false;
  QThread* deliveredOn = nullptr;
  // A 10 ms timer on the GUI thread: it can only fire while the event loop runs.
  int ticks = 0;
  QTimer timer;
  timer.setInterval(10);
  QObject::connect(&timer, &QTimer::timeout, [&] { ++ticks; });
  timer.start();
  slot.start([&](const ProgressReporter& progress) -> std::function<void()> {
    workerThread = QThread::currentThread();
    spin(1500, progress);
    return [&] {
      delivered = true;
      deliveredOn = QThread::currentThread();
    };
  });
  ASSERT_TRUE(waitUntil([&] { return delivered; }, 30000));
  timer.stop();
  EXPECT_NE(workerThread.load(), QThread::currentThread());
  EXPECT_EQ(deliveredOn, QThread::currentThread());
  // 1.5 s of work at one tick per 10 ms: the loop ran throughout (well over 30 ticks even on a
  // loaded machine, where a blocked loop would manage one or two).
  EXPECT_GT(ticks, 30);
  EXPECT_FALSE(slot.running());
}

TEST(JobSlot, AJobThatRunsOutOfMemoryFailsAloneWithAMessage) {
  JobSlot slot(QStringLiteral("similarity"));
  QString failedName;
  QString failedMessage;
  bool finished = false;
  QObject::connect(&slot, &JobSlot::failed, [&](const QString& name, const QString& message) {
    failedName = name;
    failedMessage = message;
  });
  QObject::connect(&slot, &JobSlot::finished, [&] { finished = true; });
  slot.start([](const ProgressReporter&) -> std::function<void()> { throw std::bad_alloc(); });
  ASSERT_TRUE(waitUntil([&] { return !failedName.isEmpty(); }, 10000));
  EXPECT_EQ(failedName, QStringLiteral("similarity"));
  EXPECT_TRUE(failedMessage.contains(QStringLiteral("out of memory")))
      << failedMessage.toStdString();
  EXPECT_FALSE(finished);
  EXPECT_FALSE(slot.running());
  // The slot still works.
  bool delivered = false;
  slot.start(
      [&](const ProgressReporter&) -> std::function<void()> { return [&] { delivered = true; }; });
  EXPECT_TRUE(waitUntil([&] { return delivered; }, 10000));
}

TEST(JobSlot, ANewerJobSupersedesTheRunningOne) {
  JobSlot slot(QStringLiteral("supersede"));
  std::atomic<bool> firstSawCancel{false};
  int firstDelivered = 0;
  int secondDelivered = 0;
  int cancelledSignals = 0;
  int finishedSignals = 0;
  QObject::connect(&slot, &JobSlot::cancelled, [&] { ++cancelledSignals; });
  QObject::connect(&slot, &JobSlot::finished, [&] { ++finishedSignals; });
  slot.start([&](const ProgressReporter& progress) -> std::function<void()> {
    if (!spin(20000, progress)) firstSawCancel = true;
    return [&] { ++firstDelivered; };
  });
  test::settleFor(50);
  slot.start([&](const ProgressReporter& progress) -> std::function<void()> {
    spin(50, progress);
    return [&] { ++secondDelivered; };
  });
  ASSERT_TRUE(waitUntil([&] { return !slot.running(); }, 30000));
  EXPECT_TRUE(firstSawCancel.load());
  EXPECT_EQ(firstDelivered, 0);
  EXPECT_EQ(secondDelivered, 1);
  EXPECT_EQ(cancelledSignals, 1);
  EXPECT_EQ(finishedSignals, 1);
  EXPECT_EQ(slot.generation(), 2U);
}

TEST(JobSlot, ProgressReachesTheGuiThreadAndCancelStopsTheJob) {
  JobSlot slot(QStringLiteral("progress"));
  double lastFraction = -1.0;
  QString lastMessage;
  bool cancelled = false;
  QObject::connect(&slot, &JobSlot::progress, [&](double fraction, const QString& message) {
    lastFraction = fraction;
    lastMessage = message;
  });
  QObject::connect(&slot, &JobSlot::cancelled, [&] { cancelled = true; });
  slot.start([](const ProgressReporter& progress) -> std::function<void()> {
    for (int step = 0; step < 1000 && !progress.cancelled(); ++step) {
      progress.report(step / 1000.0, "step " + std::to_string(step));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return {};
  });
  ASSERT_TRUE(waitUntil([&] { return lastFraction > 0.05; }, 30000));
  EXPECT_TRUE(lastMessage.startsWith(QStringLiteral("step ")));
  slot.cancel();
  ASSERT_TRUE(waitUntil([&] { return cancelled; }, 30000));
  EXPECT_LT(lastFraction, 0.9);  // stopped long before its 5 s were up
}

}  // namespace
}  // namespace segue::app
