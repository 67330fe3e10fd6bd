#pragma once
// Where tests find their data, and a scratch folder that cleans up after itself.

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

namespace segue::test {

inline std::filesystem::path sourceDir() { return SEGUE_SOURCE_DIR; }
inline std::filesystem::path testDataDir() { return SEGUE_TEST_DATA_DIR; }
inline std::filesystem::path sharedDataDir() { return SEGUE_SHARED_DATA_DIR; }
inline std::filesystem::path sampleSessionsDir() { return SEGUE_SAMPLE_SESSIONS_DIR; }
inline std::filesystem::path binaryDir() { return SEGUE_BINARY_DIR; }

// The path to a file of ../shared/data, or skips the test when that folder is absent
// (a user's fresh clone has no research-only captures).
#define SEGUE_REQUIRE_SHARED_DATA(relative, variable)                                   \
  const std::filesystem::path variable = ::segue::test::sharedDataDir() / (relative);   \
  if (!std::filesystem::exists(variable))                                               \
  GTEST_SKIP() << "shared data not present: " << variable.string()

// A fresh folder under the build tree, removed when the object goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("segue-test-" + tag + "-" + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace segue::test
