#pragma once
// What the corpus files share: plain little-endian numbers and length-prefixed strings, read
// with bounds checks, and whole files read into memory.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "segue/util/Status.h"

namespace segue::detail {

class ByteWriter {
 public:
  template <typename T>
  void put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    text_.append(bytes, sizeof(T));
  }
  void putString(const std::string& value) {
    put(static_cast<std::uint32_t>(value.size()));
    text_ += value;
  }
  std::string& text() { return text_; }

 private:
  std::string text_;
};

// Every read says whether the bytes were there; nothing is read past the end.
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  bool bytes(void* out, std::size_t size) {
    if (bytes_.size() - offset_ < size) return false;
    std::memcpy(out, bytes_.data() + offset_, size);
    offset_ += size;
    return true;
  }
  template <typename T>
  bool get(T& value) {
    return bytes(&value, sizeof(T));
  }
  bool getString(std::string& value) {
    std::uint32_t size = 0;
    if (!get(size) || bytes_.size() - offset_ < size) return false;
    value.assign(bytes_.data() + offset_, size);
    offset_ += size;
    return true;
  }
  std::size_t remaining() const { return bytes_.size() - offset_; }

 private:
  std::string_view bytes_;
  std::size_t offset_ = 0;
};

// The whole file; `what` names it in the message when it cannot be opened.
inline Result<std::string> readFileBytes(const std::filesystem::path& file,
                                         const std::string& what) {
  std::ifstream in(file, std::ios::binary);
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  if (!in || error) {
    return Status(StatusCode::NotFound, "cannot open " + what, Location{.file = file.string()});
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) {
    return Status(StatusCode::IoError, "cannot read " + what, Location{.file = file.string()});
  }
  return bytes;
}

}  // namespace segue::detail
