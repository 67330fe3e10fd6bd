#include "AtomicFile.h"

#include <unistd.h>

#include <system_error>

namespace segue::render::detail {

std::filesystem::path partialPathFor(const std::filesystem::path& path) {
  std::filesystem::path partial = path;
  partial.replace_filename(path.stem().string() + ".partial-" + std::to_string(::getpid()) +
                           path.extension().string());
  return partial;
}

Status commitPartial(const std::filesystem::path& partial, const std::filesystem::path& path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(partial, error);
  if (error || size == 0) {
    std::filesystem::remove(partial, error);
    return Status(StatusCode::IoError, "the exporter wrote nothing", {.file = path.string()});
  }
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::filesystem::remove(partial, error);
    return Status(StatusCode::IoError, "cannot replace the file: " + error.message(),
                  {.file = path.string()});
  }
  return Status::ok();
}

}  // namespace segue::render::detail
