#pragma once
// One background job at a time for one kind of work (a frame's cloud, a similarity matrix):
// starting a job cancels the one before it, whose result is then dropped. The work runs on
// Qt's thread pool and must not touch widgets or VTK objects; it returns a closure that the
// slot runs on the GUI thread to deliver its result.

#include <QObject>
#include <QString>

#include <cstdint>
#include <functional>
#include <memory>

#include "segue/util/Progress.h"

namespace segue::app {

class JobSlot : public QObject {
  Q_OBJECT

 public:
  // Runs on a worker thread. Returns what the GUI thread does with the result (may be empty).
  using Work = std::function<std::function<void()>(const ProgressReporter& progress)>;

  explicit JobSlot(QString name, QObject* parent = nullptr);
  // Cancels the running job and waits for it: workers may still reference what they captured.
  ~JobSlot() override;

  // Cancels any running job and starts `work`.
  void start(Work work);
  void cancel();
  bool running() const { return running_ > 0; }
  // Jobs started since construction; each start gets the next number.
  std::uint64_t generation() const { return generation_; }
  const QString& name() const { return name_; }

 signals:
  void started(const QString& name);
  // fraction in [0, 1], throttled to a few updates per second.
  void progress(double fraction, const QString& message);
  // Emitted after the result was delivered (not for cancelled or superseded jobs).
  void finished(const QString& name);
  void cancelled(const QString& name);
  // The work threw (out of memory, a library's exception): no result, no `finished`.
  void failed(const QString& name, const QString& message);

 private:
  struct Shared;
  QString name_;
  std::uint64_t generation_ = 0;
  int running_ = 0;  // jobs started whose worker has not returned yet
  CancellationToken current_;
  std::shared_ptr<Shared> shared_;
};

}  // namespace segue::app
