#pragma once
// Positions for JSON readers' messages. The parser reports a syntax error with a byte offset,
// but a number beyond the double range ("fps": 1e400) as out_of_range 406 "number overflow
// parsing '1e400'" without one; every reader turns both into a message naming file and line.

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

namespace segue {

// The 1-based line holding byte `byte` of `text` (clamped to the text).
inline std::int64_t lineOfByte(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte, text.size());
  return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n');
}

struct JsonNumberRangeError {
  std::string reason;      // "the number 1e400 is beyond the range of a double"
  std::int64_t line = -1;  // of its first occurrence; -1 when it cannot be found
};

// From the parser's out_of_range message and the text it parsed.
inline JsonNumberRangeError describeJsonNumberRange(std::string_view text, std::string_view what) {
  JsonNumberRangeError error;
  const std::size_t open = what.find('\'');
  const std::size_t close = open == std::string_view::npos ? open : what.find('\'', open + 1);
  if (close == std::string_view::npos) {
    error.reason = "a number is beyond the range of a double";
    return error;
  }
  const std::string_view token = what.substr(open + 1, close - open - 1);
  error.reason = "the number " + std::string(token) + " is beyond the range of a double";
  const std::size_t at = text.find(token);
  if (at != std::string_view::npos) error.line = lineOfByte(text, at);
  return error;
}

}  // namespace segue
