// Saves a session file atomically: the new text goes to a temporary file in the same folder,
// which is synced and renamed over the old file, and the folder is synced so the rename lasts.
// A failure at any step leaves the previous file as it was and removes the temporary one.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "SessionJson.h"
#include "segue/session/Session.h"

namespace segue {
namespace {

using session_json::OrderedJson;

// `path` as seen from `folder` (both absolute), or absolute when no relative form exists.
std::filesystem::path relativeTo(const std::filesystem::path& path,
                                 const std::filesystem::path& folder) {
  const std::filesystem::path relative = path.lexically_relative(folder);
  return relative.empty() ? path : relative;
}

Status ioError(const std::string& what, const std::filesystem::path& file, int error) {
  return Status(StatusCode::IoError, what + ": " + std::strerror(error),
                Location{.file = file.string()});
}

// Writes all of `text` to a new file `temporary`; the file is synced and closed on success.
Status writeSynced(const std::filesystem::path& temporary, const std::string& text,
                   const std::filesystem::path& previous) {
  const int descriptor = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (descriptor < 0) return ioError("cannot create a temporary file", temporary, errno);
  struct stat existing {};
  if (::stat(previous.c_str(), &existing) == 0) {
    ::fchmod(descriptor, existing.st_mode & 07777);  // a save keeps the file's permissions
  }
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t step = ::write(descriptor, text.data() + written, text.size() - written);
    if (step < 0 && errno == EINTR) continue;
    if (step <= 0) {
      const int error = step < 0 ? errno : EIO;
      ::close(descriptor);
      return ioError("cannot write the session", temporary, error);
    }
    written += static_cast<std::size_t>(step);
  }
  if (::fsync(descriptor) != 0) {
    const int error = errno;
    ::close(descriptor);
    return ioError("cannot sync the session to disk", temporary, error);
  }
  if (::close(descriptor) != 0) return ioError("cannot close the session", temporary, errno);
  return Status::ok();
}

Status replaceAtomically(const std::filesystem::path& target, const std::string& text) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path folder = target.parent_path();
  const std::filesystem::path temporary =
      folder / ("." + target.filename().string() + ".saving-" + std::to_string(::getpid()) + "-" +
                std::to_string(counter.fetch_add(1)));
  Status status = writeSynced(temporary, text, target);
  if (status && ::rename(temporary.c_str(), target.c_str()) != 0) {
    status = ioError("cannot replace the session file", target, errno);
  }
  if (!status) {
    ::unlink(temporary.c_str());
    return status;
  }
  const int directory = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory < 0) return ioError("cannot open the folder to sync it", folder, errno);
  const bool synced = ::fsync(directory) == 0;
  const int error = errno;
  ::close(directory);
  return synced ? Status::ok() : ioError("cannot sync the folder", folder, error);
}

}  // namespace

Status writeSession(Session& session, const std::filesystem::path& file) {
  const std::filesystem::path target = std::filesystem::absolute(file).lexically_normal();
  if (target.filename().empty()) {
    return Status(StatusCode::InvalidArgument, "a session file needs a file name",
                  Location{.file = file.string()});
  }
  const std::filesystem::path folder = target.parent_path();

  // Every path is rebased onto the new file's folder; the session changes only on success.
  std::vector<std::filesystem::path> capturePaths;
  OrderedJson captures = OrderedJson::array();
  for (const SessionCapture& entry : session.captures()) {
    capturePaths.push_back(relativeTo(session.resolve(entry.path), folder));
    captures.push_back({{"name", entry.name}, {"path", capturePaths.back().generic_string()}});
  }
  auto parameters = session_json::parametersToJson(session.parameters(), "parameters");
  if (!parameters) {
    Status status = parameters.status();
    return status.within(Location{.file = target.string()});
  }
  std::map<std::string, std::filesystem::path> resultFiles;
  OrderedJson results = OrderedJson::object();
  for (const auto& [key, result] : session.results()) {
    const std::string at = "results." + key;
    auto resultParameters = session_json::parametersToJson(result.parameters, at + ".parameters");
    if (!resultParameters) {
      Status status = resultParameters.status();
      return status.within(Location{.file = target.string()});
    }
    resultFiles[key] = relativeTo(session.resolve(result.file), folder);
    results[key] = {{"kind", result.kind},
                    {"file", resultFiles[key].generic_string()},
                    {"parameters", std::move(resultParameters).value()}};
  }
  OrderedJson document;
  document["format"] = "segue-session";
  document["version"] = kSessionFormatVersion;
  document["name"] = session.name();
  document["captures"] = std::move(captures);
  document["parameters"] = std::move(parameters).value();
  document["results"] = std::move(results);

  SEGUE_RETURN_IF_ERROR(replaceAtomically(target, document.dump(2) + "\n"));
  for (std::size_t i = 0; i < capturePaths.size(); ++i) {
    session.captures_[i].path = capturePaths[i];
  }
  for (auto& [key, result] : session.results_)
    result.file = resultFiles[key];
  session.filePath_ = target;
  return Status::ok();
}

}  // namespace segue
