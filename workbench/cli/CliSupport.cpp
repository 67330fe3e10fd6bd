#include "CliSupport.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <mutex>

namespace segue::cli {
namespace {

std::atomic<int> interruptCount{0};

void onInterrupt(int /*signal*/) {
  if (interruptCount.fetch_add(1) >= 1) std::_Exit(kExitCancelled);
  interruptToken().cancel();
}

}  // namespace

std::vector<CommandFactory>& commandFactories() {
  static std::vector<CommandFactory> factories;
  return factories;
}

const CancellationToken& interruptToken() {
  static const CancellationToken token;
  return token;
}

void installInterruptHandler() {
  (void)interruptToken();  // constructed before any signal can arrive
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGHUP, &action, nullptr);  // a closed terminal stops as cleanly as Ctrl-C
}

ProgressReporter stderrProgress(bool quiet) {
  if (quiet) return ProgressReporter({}, interruptToken());
  const bool terminal = isatty(STDERR_FILENO) != 0;
  struct State {
    std::mutex mutex;
    std::chrono::steady_clock::time_point last{};
    int lastPercent = -1;
  };
  auto state = std::make_shared<State>();
  auto sink = [state, terminal](double fraction, std::string_view message) {
    std::lock_guard lock(state->mutex);
    // One bar that only rises: parallel parts of a step may report out of order.
    const int percent = std::max(state->lastPercent, static_cast<int>(fraction * 100.0 + 0.5));
    const auto now = std::chrono::steady_clock::now();
    // Throttle: a terminal line updates at most 10 times a second; a log gets a line every 10 %
    // and, on long work, at least one every 5 seconds, so that a batch job shows it is alive.
    if (terminal) {
      if (percent != 100 && now - state->last < std::chrono::milliseconds(100)) return;
    } else if (percent / 10 == state->lastPercent / 10 && percent != 100 &&
               now - state->last < std::chrono::seconds(5)) {
      return;
    } else if (percent == state->lastPercent && now - state->last < std::chrono::seconds(5)) {
      return;
    }
    state->last = now;
    state->lastPercent = percent;
    if (terminal) {
      std::fprintf(stderr, "\r\033[K[%3d%%] %.*s", percent, static_cast<int>(message.size()),
                   message.data());
      if (percent >= 100) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "[%3d%%] %.*s\n", percent, static_cast<int>(message.size()),
                   message.data());
    }
    std::fflush(stderr);
  };
  return ProgressReporter(sink, interruptToken());
}

int reportFailure(const std::string& command, const Status& status) {
  std::cerr << "segue " << command << ": " << status.describe() << "\n";
  return status.code() == StatusCode::Cancelled ? kExitCancelled : kExitDataError;
}

}  // namespace segue::cli
