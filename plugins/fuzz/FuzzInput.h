#pragma once
// The readers under fuzz take file paths: each input is written to one scratch file per
// process, then read back through the real reader.

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace segue::fuzz {

inline std::filesystem::path writeInput(const std::uint8_t* data, std::size_t size,
                                        const std::string& fileName) {
  static const std::filesystem::path folder = [] {
    auto path =
        std::filesystem::temp_directory_path() / ("segue-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  const auto file = folder / fileName;
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

}  // namespace segue::fuzz
