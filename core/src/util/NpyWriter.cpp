#include "segue/util/NpyWriter.h"

#include <algorithm>
#include <bit>
#include <vector>

#include "segue/util/AtomicFile.h"

namespace segue {

std::string npyShapeText(std::span<const std::int64_t> shape) {
  if (shape.empty()) return "()";
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(shape[i]);
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

std::string npyHeader(std::string_view descriptor, std::span<const std::int64_t> shape) {
  std::string dictionary = "{'descr': '" + std::string(descriptor) +
                           "', 'fortran_order': False, 'shape': " + npyShapeText(shape) + ", }";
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

std::string npyFloat32Header(std::int64_t rows, std::int64_t cols) {
  const std::int64_t shape[2] = {rows, cols};
  return npyHeader("<f4", shape);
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
  AtomicFileWriter out(file);
  SEGUE_RETURN_IF_ERROR(out.append(npyFloat32Header(rows, cols)));
  if constexpr (std::endian::native == std::endian::little) {
    SEGUE_RETURN_IF_ERROR(out.append(
        std::string_view(reinterpret_cast<const char*>(values.data()), values.size_bytes())));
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
      SEGUE_RETURN_IF_ERROR(out.append(
          std::string_view(reinterpret_cast<const char*>(chunk.data()), chunk.size() * 4)));
    }
  }
  SEGUE_RETURN_IF_ERROR(out.commit());
  return Status::ok();
}

}  // namespace segue
