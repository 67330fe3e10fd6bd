#pragma once
// Long algorithms report progress to a sink and poll a cancellation token between steps.

#include <atomic>
#include <functional>
#include <memory>
#include <string_view>

namespace segue {

// Shared between the job and whoever may stop it (a GUI, Ctrl-C, a newer job).
class CancellationToken {
 public:
  CancellationToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  void cancel() const { flag_->store(true, std::memory_order_relaxed); }
  bool isCancelled() const { return flag_->load(std::memory_order_relaxed); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

// fraction in [0, 1]; message says what is being done ("rendering frame 120 of 540").
using ProgressSink = std::function<void(double fraction, std::string_view message)>;

// Reports through an optional sink; cheap to call in loops.
class ProgressReporter {
 public:
  ProgressReporter(ProgressSink sink, CancellationToken token)
      : sink_(std::move(sink)), token_(std::move(token)) {}
  ProgressReporter() = default;

  void report(double fraction, std::string_view message) const {
    if (sink_) sink_(fraction, message);
  }
  bool cancelled() const { return token_.isCancelled(); }
  const CancellationToken& token() const { return token_; }

  // A reporter for one step of a longer job: its [0, 1] maps onto [from, to] of this one, and it
  // shares this one's cancellation.
  ProgressReporter stage(double from, double to) const {
    return ProgressReporter(
        [outer = *this, from, to](double fraction, std::string_view message) {
          outer.report(from + fraction * (to - from), message);
        },
        token_);
  }

 private:
  ProgressSink sink_;
  CancellationToken token_;
};

}  // namespace segue
