#pragma once
// The captures an analysis command works on: each argument names a capture (any readable
// format) or a session, whose captures are all taken. Shared by segment, reestimate and
// smoothness.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "segue/capture/NativeFormat.h"
#include "segue/session/Session.h"

namespace segue::cli {

struct LoadedCapture {
  std::shared_ptr<Capture> capture;
  std::string name;              // as the session lists it, else the capture's own
  std::filesystem::path folder;  // where it lies on disk (for caches); empty when unknown
};

// `sessionParameters`, when given, receives the parameters of the first session among the inputs.
inline Result<std::vector<LoadedCapture>> loadCaptureInputs(
    const std::vector<std::string>& inputs, const ProgressReporter& progress,
    std::optional<ParameterSet>* sessionParameters = nullptr) {
  std::vector<LoadedCapture> loaded;
  for (const std::string& input : inputs) {
    // A capture folder is a capture even if a session file lies in it.
    const auto sessionFile =
        isNativeCapture(input) ? std::nullopt : findSessionFile(std::filesystem::path(input));
    if (sessionFile) {
      auto session = readSession(*sessionFile, progress);
      if (!session) return session.status();
      if (sessionParameters != nullptr && !*sessionParameters) {
        *sessionParameters = session->parameters();
      }
      for (const SessionCapture& entry : session->captures()) {
        if (!entry.capture) {
          return Status(StatusCode::NotFound, "session capture '" + entry.name + "' is not loaded",
                        Location{.file = sessionFile->string()});
        }
        loaded.push_back({entry.capture, entry.name, session->resolve(entry.path)});
      }
      continue;
    }
    auto capture = openCapture(input);
    if (!capture) return capture.status();
    std::filesystem::path folder = input;
    if (folder.filename() == "capture.json") folder = folder.parent_path();
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) folder.clear();
    auto shared = std::make_shared<Capture>(std::move(capture).value());
    loaded.push_back({shared, shared->name(), folder});
  }
  return loaded;
}

}  // namespace segue::cli
