#include "runtime/GuiTaskQueue.h"

#include <QTimer>

namespace segue::app {

GuiTaskQueue& GuiTaskQueue::instance() {
  static GuiTaskQueue* queue = new GuiTaskQueue;  // lives as long as the application
  return *queue;
}

void GuiTaskQueue::enqueue(QObject* owner, std::function<void()> task) {
  queue_.emplace_back(owner, std::move(task));
  if (!scheduled_) schedule(0);
}

void GuiTaskQueue::schedule(int delayMs) {
  scheduled_ = true;
  QTimer::singleShot(delayMs, this, &GuiTaskQueue::runNext);
}

void GuiTaskQueue::runNext() {
  scheduled_ = false;
  while (!queue_.empty()) {
    auto [owner, task] = std::move(queue_.front());
    queue_.pop_front();
    if (owner.isNull()) continue;
    task();
    break;
  }
  // A timer, not a posted event, for the next one: posted events can all be delivered in one
  // pass, while timers and input get their turn between timer events.
  if (!queue_.empty()) schedule(1);
}

}  // namespace segue::app
