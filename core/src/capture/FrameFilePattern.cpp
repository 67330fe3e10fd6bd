#include "FrameFilePattern.h"

#include <charconv>

namespace segue {

Result<FrameFilePattern> FrameFilePattern::parse(std::string_view text) {
  const auto fail = [&text](const std::string& why) {
    return Status(StatusCode::Unsupported, "frame file pattern '" + std::string(text) + "' " + why +
                                               "; expected a name with one %d or %0Nd, e.g. "
                                               "\"%06d.png\"");
  };
  const std::size_t percent = text.find('%');
  if (percent == std::string_view::npos) return fail("has no frame number");
  std::size_t cursor = percent + 1;
  int width = 0;
  if (cursor < text.size() && text[cursor] == '0') {
    ++cursor;
    const auto [end, error] =
        std::from_chars(text.data() + cursor, text.data() + text.size(), width);
    if (error != std::errc() || width < 1 || width > 18) return fail("has a bad field width");
    cursor = static_cast<std::size_t>(end - text.data());
  }
  if (cursor >= text.size() || text[cursor] != 'd') return fail("has a conversion other than %d");
  FrameFilePattern pattern;
  pattern.text_ = std::string(text);
  pattern.prefix_ = std::string(text.substr(0, percent));
  pattern.suffix_ = std::string(text.substr(cursor + 1));
  pattern.width_ = width;
  const std::string rest = pattern.prefix_ + pattern.suffix_;
  if (rest.find('%') != std::string::npos) return fail("has more than one conversion");
  if (rest.find('/') != std::string::npos || rest.find('\\') != std::string::npos) {
    return fail("names a sub-folder");
  }
  return pattern;
}

std::string FrameFilePattern::fileName(std::int64_t frame) const {
  std::string digits = std::to_string(frame);
  if (static_cast<int>(digits.size()) < width_) {
    digits.insert(0, static_cast<std::size_t>(width_) - digits.size(), '0');
  }
  return prefix_ + digits + suffix_;
}

std::optional<std::int64_t> FrameFilePattern::frameOf(std::string_view name) const {
  if (name.size() <= prefix_.size() + suffix_.size()) return std::nullopt;
  if (name.substr(0, prefix_.size()) != prefix_) return std::nullopt;
  if (name.substr(name.size() - suffix_.size()) != suffix_) return std::nullopt;
  const std::string_view digits =
      name.substr(prefix_.size(), name.size() - prefix_.size() - suffix_.size());
  std::int64_t frame = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), frame);
  if (error != std::errc() || end != digits.data() + digits.size() || frame < 0) {
    return std::nullopt;
  }
  // Only the canonical spelling counts, so two files can never claim the same frame.
  if (fileName(frame) != name) return std::nullopt;
  return frame;
}

}  // namespace segue
