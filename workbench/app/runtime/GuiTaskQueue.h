#pragma once
// Heavy work on the GUI thread, one task per turn of the event loop: applying a job's result
// and rendering a 3D view each take tens of milliseconds under software OpenGL. When several
// arrive together, running them back to back would hold the GUI thread for their sum; queued
// here, each waits for a later turn, and input, timers and paints are handled in between.

#include <QObject>
#include <QPointer>

#include <deque>
#include <functional>
#include <utility>

namespace segue::app {

class GuiTaskQueue final : public QObject {
 public:
  static GuiTaskQueue& instance();

  // Queues `task` for `owner`; it is dropped if the owner is destroyed first. Tasks run in
  // the order queued.
  void enqueue(QObject* owner, std::function<void()> task);

 private:
  GuiTaskQueue() = default;
  void schedule(int delayMs);
  void runNext();

  std::deque<std::pair<QPointer<QObject>, std::function<void()>>> queue_;
  bool scheduled_ = false;
};

}  // namespace segue::app
