#pragma once
// Locale-independent number text for the files the animation area writes (BVH, CSV).

#include <array>
#include <charconv>
#include <string>
#include <string_view>

namespace segue::detail {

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

}  // namespace segue::detail
