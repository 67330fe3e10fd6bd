#pragma once
// What every GUI test starts from: the synthetic session most tests open, and a workbench
// window shown at 1280x900 with the default layout (errors to stderr, no message boxes) that
// opens a session and waits until it has settled.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <memory>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "SyntheticSession.h"

namespace segue::test {

// Two short clips of the motion-graph paper's motions (60 and 45 frames), kept in the build tree.
inline Result<std::filesystem::path> workbenchSession() {
  return cachedSyntheticSession("workbench",
                                {{.motion = "stretching_arms", .seconds = 2.0, .seed = 3},
                                 {.motion = "swinging_arms", .seconds = 1.5, .seed = 4}});
}

inline std::unique_ptr<app::MainWindow> makeTestWindow() {
  auto window = std::make_unique<app::MainWindow>(
      app::MainWindow::Options{.interactive = false, .restoreLayout = false});
  window->resize(1280, 900);
  window->show();
  return window;
}

// Opens `session` and processes events until it holds `captures` captures, every view has
// settled and `ready` (when given) holds.
inline ::testing::AssertionResult openAndSettle(app::MainWindow& window,
                                                const std::filesystem::path& session, int captures,
                                                const std::function<bool()>& ready = {},
                                                int timeoutMs = 120000) {
  window.session().openSession(session);
  const bool settled = waitUntil(
      [&] {
        return window.session().captureCount() == captures && window.settled() &&
               (!ready || ready());
      },
      timeoutMs);
  if (settled) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "the session did not settle within " << timeoutMs / 1000
                                       << " s: " << window.lastError().toStdString();
}

}  // namespace segue::test
