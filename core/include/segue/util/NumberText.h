#pragma once
// Locale-independent number text: for the files Segue writes (BVH, CSV, JSON) and for the
// numbers in messages ("between 0.5 s and 10 s", not "0.500000 s").

#include <array>
#include <charconv>
#include <string>
#include <string_view>

namespace segue {

// The shortest text that reads back as the same double: 0.5, 10, 0.123.
inline std::string shortestText(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return error == std::errc() ? std::string(buffer.data(), end) : std::to_string(value);
}

namespace detail {

// Fixed-point with `decimals` digits; a negative zero is written as zero.
inline void appendFixed(std::string& out, double value, int decimals) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::fixed, decimals);
  std::string_view digits(buffer.data(), static_cast<std::size_t>(result.ptr - buffer.data()));
  if (!digits.empty() && digits.front() == '-' &&
      digits.find_first_not_of("-0.") == std::string_view::npos) {
    digits.remove_prefix(1);
  }
  out.append(digits);
}

}  // namespace detail
}  // namespace segue
