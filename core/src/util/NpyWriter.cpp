#include "segue/util/NpyWriter.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cstring>
#include <vector>

namespace segue {
namespace {

Status ioError(const std::filesystem::path& file, const std::string& what) {
  return Status(StatusCode::IoError, what + ": " + std::strerror(errno),
                Location{.file = file.string()});
}

// Writes all of `bytes`, retrying short writes.
bool writeAll(int descriptor, const char* bytes, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(descriptor, bytes, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

}  // namespace

std::string npyFloat32Header(std::int64_t rows, std::int64_t cols) {
  std::string dictionary = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                           std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  // Magic (6) + version (2) + length (2) + dictionary + padding + '\n' is a multiple of 64, so
  // the data that follows is aligned for memory mapping.
  const std::size_t unpadded = 10 + dictionary.size() + 1;
  dictionary.append((64 - unpadded % 64) % 64, ' ');
  dictionary += '\n';
  std::string header("\x93NUMPY\x01\x00", 8);
  const auto length = static_cast<std::uint16_t>(dictionary.size());
  header += static_cast<char>(length & 0xFFU);
  header += static_cast<char>(length >> 8U);
  return header + dictionary;
}

Status writeNpyFloat32(const std::filesystem::path& file, std::span<const float> values,
                       std::int64_t rows, std::int64_t cols) {
  const Location where{.file = file.string()};
  if (rows < 0 || cols < 0 ||
      static_cast<std::uint64_t>(rows) * static_cast<std::uint64_t>(cols) != values.size()) {
    return Status(StatusCode::InvalidArgument,
                  "a " + std::to_string(rows) + " x " + std::to_string(cols) +
                      " array needs that many values, got " + std::to_string(values.size()),
                  where);
  }
  static std::atomic<unsigned> counter{0};
  std::filesystem::path temporary = file;
  temporary += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const int descriptor = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor < 0) return ioError(file, "cannot create " + temporary.string());

  auto fail = [&](const std::string& what) {
    Status status = ioError(file, what);
    ::close(descriptor);
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return status;
  };
  const std::string header = npyFloat32Header(rows, cols);
  if (!writeAll(descriptor, header.data(), header.size())) return fail("cannot write the header");
  if constexpr (std::endian::native == std::endian::little) {
    if (!writeAll(descriptor, reinterpret_cast<const char*>(values.data()), values.size_bytes())) {
      return fail("cannot write the data");
    }
  } else {
    // Byte-swap in chunks so the file is little-endian whatever the host.
    std::vector<std::uint32_t> chunk;
    for (std::size_t begin = 0; begin < values.size(); begin += 65536) {
      const std::size_t end = std::min(values.size(), begin + 65536);
      chunk.resize(end - begin);
      for (std::size_t i = begin; i < end; ++i) {
        const auto bits = std::bit_cast<std::uint32_t>(values[i]);
        chunk[i - begin] = ((bits & 0xFFU) << 24U) | ((bits & 0xFF00U) << 8U) |
                           ((bits >> 8U) & 0xFF00U) | (bits >> 24U);
      }
      if (!writeAll(descriptor, reinterpret_cast<const char*>(chunk.data()), chunk.size() * 4)) {
        return fail("cannot write the data");
      }
    }
  }
  if (::fsync(descriptor) != 0) return fail("cannot flush to disk");
  if (::close(descriptor) != 0) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return ioError(file, "cannot close");
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) {
    const std::string reason = error.message();
    std::filesystem::remove(temporary, error);
    return Status(StatusCode::IoError, "cannot move the finished file into place: " + reason,
                  where);
  }
  return Status::ok();
}

}  // namespace segue
