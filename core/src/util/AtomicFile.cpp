#include "segue/util/AtomicFile.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

namespace segue {
namespace {

Status ioError(const std::filesystem::path& file, const std::string& what) {
  return Status(StatusCode::IoError, what + ": " + std::strerror(errno),
                Location{.file = file.string()});
}

// Unique across processes (pid) and threads of this one (counter).
std::filesystem::path temporaryBeside(const std::filesystem::path& file) {
  static std::atomic<unsigned> counter{0};
  // Appended piece by piece: GCC 12 misreports `"." + std::string` at -O2 (-Wrestrict).
  std::string name = ".";
  name += file.filename().string();
  name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  return file.parent_path() / name;
}

Status writeTemporary(const std::filesystem::path& file, const std::filesystem::path& temporary,
                      std::string_view content) {
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return ioError(file, "cannot create a temporary file beside it");
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      Status error = ioError(file, "cannot write");
      ::close(fd);
      ::unlink(temporary.c_str());
      return error;
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    Status error = ioError(file, "cannot flush to disk");
    ::unlink(temporary.c_str());
    return error;
  }
  return Status::ok();
}

}  // namespace

Status writeFileAtomically(const std::filesystem::path& file, std::string_view content) {
  const PendingFile pending{file, std::string(content)};
  return writeFilesAtomically(std::span<const PendingFile>(&pending, 1));
}

Status writeFilesAtomically(std::span<const PendingFile> files) {
  std::vector<std::filesystem::path> temporaries;
  for (const PendingFile& pending : files) {
    std::error_code ec;
    const std::filesystem::path folder = pending.file.parent_path().empty()
                                             ? std::filesystem::path(".")
                                             : pending.file.parent_path();
    if (!std::filesystem::is_directory(folder, ec)) {
      for (const auto& t : temporaries)
        ::unlink(t.c_str());
      return Status(StatusCode::IoError, "folder does not exist",
                    Location{.file = pending.file.string()});
    }
    const std::filesystem::path temporary = temporaryBeside(pending.file);
    Status status = writeTemporary(pending.file, temporary, pending.content);
    if (!status.isOk()) {
      for (const auto& t : temporaries)
        ::unlink(t.c_str());
      return status;
    }
    temporaries.push_back(temporary);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(temporaries[i].c_str(), files[i].file.c_str()) != 0) {
      Status error = ioError(files[i].file, "cannot replace");
      for (std::size_t k = i; k < temporaries.size(); ++k)
        ::unlink(temporaries[k].c_str());
      return error;
    }
  }
  return Status::ok();
}

}  // namespace segue
