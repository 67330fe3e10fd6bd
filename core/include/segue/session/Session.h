#pragma once
// A session: several captures plus the parameters and results of the work done on them.
// Stored as a versioned JSON file (docs/session-format.md) whose capture paths are relative to
// the session file; saved atomically so a crash never loses the previous save.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "segue/capture/Capture.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

inline constexpr int kSessionFormatVersion = 1;

// A named parameter value; every tunable of the pipeline lives in one of these.
using ParameterValue =
    std::variant<bool, std::int64_t, double, std::string, std::vector<std::string>>;

class ParameterSet {
 public:
  void set(const std::string& key, ParameterValue value) { values_[key] = std::move(value); }
  bool contains(const std::string& key) const { return values_.count(key) != 0; }
  const ParameterValue* find(const std::string& key) const;
  double getDouble(const std::string& key, double fallback) const;  // accepts int64 too
  std::int64_t getInt(const std::string& key, std::int64_t fallback) const;
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key, const std::string& fallback) const;
  std::vector<std::string> getStrings(const std::string& key,
                                      const std::vector<std::string>& fallback) const;
  const std::map<std::string, ParameterValue>& values() const { return values_; }
  bool operator==(const ParameterSet&) const = default;

 private:
  std::map<std::string, ParameterValue> values_;
};

// A computed result kept with the session: where its file lies (relative to the session
// file) and the parameters that produced it, so stale results can be told from fresh ones.
struct SessionResult {
  std::string kind;            // "similarity", "reestimation", ...
  std::filesystem::path file;  // relative to the session file
  ParameterSet parameters;
  bool operator==(const SessionResult&) const = default;
};

struct SessionCapture {
  std::string name;
  std::filesystem::path path;        // as written in the file: relative to the session file
  std::shared_ptr<Capture> capture;  // loaded capture (null until loaded)
};

class Session {
 public:
  Session() = default;
  explicit Session(std::string name) : name_(std::move(name)) {}

  const std::string& name() const { return name_; }
  void setName(std::string name) { name_ = std::move(name); }

  // The file the session was read from or last saved to (empty for a new session).
  const std::filesystem::path& filePath() const { return filePath_; }

  const std::vector<SessionCapture>& captures() const { return captures_; }
  std::vector<SessionCapture>& captures() { return captures_; }
  const SessionCapture* findCapture(std::string_view name) const;
  // Adds a loaded capture stored at `path` (absolute, or relative to the session file).
  // Refuses a duplicate name.
  Status addCapture(std::shared_ptr<Capture> capture, std::filesystem::path path);

  ParameterSet& parameters() { return parameters_; }
  const ParameterSet& parameters() const { return parameters_; }
  std::map<std::string, SessionResult>& results() { return results_; }
  const std::map<std::string, SessionResult>& results() const { return results_; }

  // Absolute path of a capture entry, resolved against the session file's folder (the current
  // folder for a session not yet read or saved).
  std::filesystem::path resolve(const std::filesystem::path& relative) const;

  friend Result<Session> readSession(const std::filesystem::path&, const ProgressReporter&);
  friend Status writeSession(Session&, const std::filesystem::path&);

 private:
  std::string name_;
  std::filesystem::path filePath_;
  std::vector<SessionCapture> captures_;
  ParameterSet parameters_;
  std::map<std::string, SessionResult> results_;
};

// Reads the session file and opens every capture it lists. Any failure leaves nothing behind:
// the result is the error, naming the capture and its problem.
Result<Session> readSession(const std::filesystem::path& file,
                            const ProgressReporter& progress = {});

// Writes atomically (temporary file in the same folder, fsync, rename) and sets filePath().
// Capture paths are stored relative to the new file's folder.
Status writeSession(Session& session, const std::filesystem::path& file);

// Opens whatever `path` names: a native capture folder or any other capture format core knows.
Result<Capture> openCapture(const std::filesystem::path& path,
                            std::size_t cacheBytes = Capture::kDefaultCacheBytes);

// The session file `path` names: a .json file other than capture.json, or in a folder its
// session.segue.json, session.json or only *.segue.json. nullopt when it names no session.
std::optional<std::filesystem::path> findSessionFile(const std::filesystem::path& path);

// Formats beyond the native one come from plugins, which session cannot depend on: the plugin
// host installs this hook (installPluginCaptureOpener) and openCapture consults it for paths
// the native reader does not take. It returns nullopt when no importer claims the path.
using CaptureOpenerHook =
    std::function<std::optional<Result<Capture>>(const std::filesystem::path&, std::size_t)>;
inline CaptureOpenerHook& captureOpenerHook() {
  static CaptureOpenerHook hook;
  return hook;
}

}  // namespace segue
