#include "segue/util/AtomicFile.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace segue {
namespace {

Status ioError(const std::filesystem::path& file, const std::string& what, int error) {
  return Status(StatusCode::IoError, what + ": " + std::strerror(error),
                Location{.file = file.string()});
}

// Unique across processes (pid) and threads of this one (counter).
std::filesystem::path temporaryBeside(const std::filesystem::path& file) {
  static std::atomic<unsigned> counter{0};
  // Appended piece by piece: GCC 12 misreports `"." + std::string` at -O2 (-Wrestrict).
  // The extension stays last: libraries that write the temporary may choose a format by it.
  std::string name = ".";
  name += file.stem().string();
  name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  name += file.extension().string();
  return file.parent_path() / name;
}

std::filesystem::path folderOf(const std::filesystem::path& file) {
  return file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
}

// The rename is durable only once the folder's entry is on disk too. A file system that cannot
// sync a folder (some network ones) is not an error: the data itself was synced.
void syncFolder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

int removeStaleTemporaries(const std::filesystem::path& folder, const std::string& prefix) {
  std::error_code ec;
  std::filesystem::directory_iterator entries(folder, ec);
  if (ec) return 0;
  int removed = 0;
  const auto now = std::filesystem::file_time_type::clock::now();
  for (const auto& entry : entries) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos || dash == prefix.size()) continue;
    long pid = 0;
    try {
      pid = std::stol(name.substr(prefix.size(), dash - prefix.size()));
    } catch (const std::exception&) {
      continue;
    }
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours
    const auto modified = std::filesystem::last_write_time(entry.path(), ec);
    if (ec || now - modified < std::chrono::minutes(1)) continue;
    if (std::filesystem::remove_all(entry.path(), ec) > 0 && !ec) ++removed;
  }
  return removed;
}

AtomicFileWriter::AtomicFileWriter(std::filesystem::path target)
    : target_(std::move(target)), temporary_(temporaryBeside(target_)) {
  removeStaleTemporaries(folderOf(target_), "." + target_.stem().string() + ".tmp-");
}

AtomicFileWriter::~AtomicFileWriter() {
  if (descriptor_ >= 0) ::close(descriptor_);
  if (!committed_) ::unlink(temporary_.c_str());
}

Status AtomicFileWriter::openIfNeeded() {
  if (descriptor_ >= 0 || !failure_) return failure_;
  std::error_code ec;
  if (!std::filesystem::is_directory(folderOf(target_), ec)) {
    failure_ = Status(StatusCode::IoError, "folder does not exist: " + folderOf(target_).string(),
                      Location{.file = target_.string()});
    return failure_;
  }
  descriptor_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor_ < 0)
    failure_ = ioError(target_, "cannot create a temporary file beside it", errno);
  return failure_;
}

Status AtomicFileWriter::append(std::string_view bytes) {
  if (finished_)
    return Status(StatusCode::Internal, "append after finish", {.file = target_.string()});
  SEGUE_RETURN_IF_ERROR(openIfNeeded());
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(descriptor_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      failure_ = ioError(target_, "cannot write", errno);
      return failure_;
    }
    written += static_cast<std::size_t>(n);
  }
  return Status::ok();
}

Status AtomicFileWriter::finish(bool allowEmpty) {
  if (finished_) return failure_;
  finished_ = true;
  if (!failure_) return failure_;
  if (descriptor_ < 0) {
    // Written by someone else through temporary(), or nothing appended.
    descriptor_ = ::open(temporary_.c_str(), O_WRONLY | O_CLOEXEC);
    if (descriptor_ < 0 && errno == ENOENT && allowEmpty) {
      SEGUE_RETURN_IF_ERROR(openIfNeeded());
    } else if (descriptor_ < 0) {
      failure_ = errno == ENOENT
                     ? Status(StatusCode::IoError, "nothing was written",
                              Location{.file = target_.string()})
                     : ioError(target_, "cannot reopen the finished temporary file", errno);
      return failure_;
    }
  }
  struct stat info {};
  if (!allowEmpty && ::fstat(descriptor_, &info) == 0 && info.st_size == 0) {
    failure_ =
        Status(StatusCode::IoError, "nothing was written", Location{.file = target_.string()});
    return failure_;
  }
  const bool synced = ::fsync(descriptor_) == 0;
  const int syncError = errno;
  const bool closed = ::close(descriptor_) == 0;
  const int closeError = errno;
  descriptor_ = -1;
  if (!synced) failure_ = ioError(target_, "cannot flush to disk", syncError);
  if (synced && !closed) failure_ = ioError(target_, "cannot close", closeError);
  return failure_;
}

Status AtomicFileWriter::commit(bool allowEmpty) {
  SEGUE_RETURN_IF_ERROR(finish(allowEmpty));
  if (committed_) return Status::ok();
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
    failure_ = ioError(target_, "cannot replace", errno);
    return failure_;
  }
  committed_ = true;
  syncFolder(folderOf(target_));
  return Status::ok();
}

Status writeFileAtomically(const std::filesystem::path& file, std::string_view content) {
  AtomicFileWriter writer(file);
  SEGUE_RETURN_IF_ERROR(writer.append(content));
  return writer.commit();
}

Status writeFilesAtomically(std::span<const PendingFile> files) {
  std::vector<std::unique_ptr<AtomicFileWriter>> writers;
  for (const PendingFile& pending : files) {
    writers.push_back(std::make_unique<AtomicFileWriter>(pending.file));
    SEGUE_RETURN_IF_ERROR(writers.back()->append(pending.content));
    SEGUE_RETURN_IF_ERROR(writers.back()->finish());
  }
  for (const auto& writer : writers)
    SEGUE_RETURN_IF_ERROR(writer->commit());
  return Status::ok();
}

}  // namespace segue
