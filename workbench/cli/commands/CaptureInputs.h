#pragma once
// The captures an analysis command works on: each argument names a capture (any readable
// format) or a session, whose captures are all taken. Shared by segment, reestimate and
// smoothness.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "segue/session/Session.h"

namespace segue::cli {

struct LoadedCapture {
  std::shared_ptr<Capture> capture;
  std::filesystem::path folder;  // where it lies on disk (for caches); empty when unknown
};

inline Result<std::vector<LoadedCapture>> loadCaptureInputs(const std::vector<std::string>& inputs,
                                                            const ProgressReporter& progress) {
  std::vector<LoadedCapture> loaded;
  for (const std::string& input : inputs) {
    if (const auto sessionFile = findSessionFile(input)) {
      auto session = readSession(*sessionFile, progress);
      if (!session) return session.status();
      for (const SessionCapture& entry : session->captures()) {
        if (!entry.capture) {
          return Status(StatusCode::NotFound, "session capture '" + entry.name + "' is not loaded",
                        Location{.file = sessionFile->string()});
        }
        loaded.push_back({entry.capture, session->resolve(entry.path)});
      }
      continue;
    }
    auto capture = openCapture(input);
    if (!capture) return capture.status();
    std::filesystem::path folder = input;
    if (folder.filename() == "capture.json") folder = folder.parent_path();
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) folder.clear();
    loaded.push_back({std::make_shared<Capture>(std::move(capture).value()), folder});
  }
  return loaded;
}

}  // namespace segue::cli
