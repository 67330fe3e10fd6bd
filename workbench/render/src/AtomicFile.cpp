#include "AtomicFile.h"

#include <unistd.h>

#include <fstream>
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

Status writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path partial = partialPathFor(path);
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      return Status(StatusCode::IoError, "cannot write the file", {.file = path.string()});
    }
  }
  return commitPartial(partial, path);
}

}  // namespace segue::render::detail
