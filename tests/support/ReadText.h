#pragma once
// A whole file as bytes, for tests that compare what was written.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace segue::test {

inline std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace segue::test
