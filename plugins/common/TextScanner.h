#pragma once
// Reading text formats token by token while knowing the line, so every diagnostic can say
// where the file went wrong. Shared by the plugins' text readers.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "segue/util/Status.h"

namespace segue::plugins {

// The whole file, refused when larger than `maxBytes` (text captures are small; a bigger file
// is a mistake, not something to allocate for).
Result<std::string> readTextFile(const std::filesystem::path& path,
                                 std::uint64_t maxBytes = std::uint64_t{1} << 31U);

// Whitespace-separated tokens (any of " \t\r\n" plus the given extra separators).
class TextScanner {
 public:
  TextScanner(std::string_view text, std::string file, std::string_view extraSeparators = {});

  bool atEnd();  // skips separators first
  std::int64_t line() const { return line_; }
  Location here() const { return Location{.file = file_, .line = line_}; }

  // The next token; empty at the end of the text.
  std::string_view token();
  // The next token as a number; `what` names it in the diagnostic ("frame count").
  Result<double> number(std::string_view what);
  Result<std::int64_t> integer(std::string_view what);
  // The rest of the current line (without the line break); moves to the next line.
  std::string_view restOfLine();

 private:
  bool isSeparator(char c) const;
  void skipSeparators();

  std::string_view text_;
  std::string file_;
  std::string extraSeparators_;
  std::size_t position_ = 0;
  std::int64_t line_ = 1;
};

// Parses a whole token as a finite double / integer (no trailing characters).
bool parseDouble(std::string_view token, double& value);
bool parseInteger(std::string_view token, std::int64_t& value);

// Kinect SDK skeleton space (+x to the sensor's left, +y up, +z forward) to the camera's
// optical frame (+x right, +y down, +z forward): a rotation of 180 degrees about z.
inline Eigen::Vector3f kinectToOptical(double x, double y, double z) {
  return {static_cast<float>(-x), static_cast<float>(-y), static_cast<float>(z)};
}

}  // namespace segue::plugins
