#include "TextScanner.h"

#include <charconv>
#include <cmath>
#include <fstream>

namespace segue::plugins {

Result<std::string> readTextFile(const std::filesystem::path& path, std::uint64_t maxBytes) {
  const Location where{.file = path.string()};
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) return Status(StatusCode::NotFound, "cannot read: " + error.message(), where);
  if (size > maxBytes) {
    return Status(StatusCode::Unsupported,
                  "file is " + std::to_string(size) + " bytes, more than the " +
                      std::to_string(maxBytes) + " this reader accepts",
                  where);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::IoError, "cannot open for reading", where);
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size) {
    return Status(StatusCode::IoError, "read fewer bytes than the file holds", where);
  }
  return text;
}

bool parseDouble(std::string_view token, double& value) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size() && std::isfinite(value);
}

bool parseInteger(std::string_view token, std::int64_t& value) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

TextScanner::TextScanner(std::string_view text, std::string file, std::string_view extraSeparators)
    : text_(text), file_(std::move(file)), extraSeparators_(extraSeparators) {}

bool TextScanner::isSeparator(char c) const {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' ||
         extraSeparators_.find(c) != std::string::npos;
}

void TextScanner::skipSeparators() {
  while (position_ < text_.size() && isSeparator(text_[position_])) {
    if (text_[position_] == '\n') ++line_;
    ++position_;
  }
}

bool TextScanner::atEnd() {
  skipSeparators();
  return position_ >= text_.size();
}

std::string_view TextScanner::token() {
  skipSeparators();
  const std::size_t start = position_;
  while (position_ < text_.size() && !isSeparator(text_[position_]))
    ++position_;
  return text_.substr(start, position_ - start);
}

Result<double> TextScanner::number(std::string_view what) {
  const std::int64_t lineOfToken = (skipSeparators(), line_);
  const std::string_view raw = token();
  double value = 0.0;
  if (raw.empty()) {
    return Status(StatusCode::Truncated, "file ends where " + std::string(what) + " was expected",
                  Location{.file = file_, .line = lineOfToken});
  }
  if (!parseDouble(raw, value)) {
    return Status(StatusCode::Malformed,
                  "expected " + std::string(what) + " (a finite number), found '" +
                      std::string(raw.substr(0, 40)) + "'",
                  Location{.file = file_, .line = lineOfToken});
  }
  return value;
}

Result<std::int64_t> TextScanner::integer(std::string_view what) {
  const std::int64_t lineOfToken = (skipSeparators(), line_);
  const std::string_view raw = token();
  std::int64_t value = 0;
  if (raw.empty()) {
    return Status(StatusCode::Truncated, "file ends where " + std::string(what) + " was expected",
                  Location{.file = file_, .line = lineOfToken});
  }
  if (!parseInteger(raw, value)) {
    return Status(StatusCode::Malformed,
                  "expected " + std::string(what) + " (an integer), found '" +
                      std::string(raw.substr(0, 40)) + "'",
                  Location{.file = file_, .line = lineOfToken});
  }
  return value;
}

std::string_view TextScanner::restOfLine() {
  const std::size_t start = position_;
  while (position_ < text_.size() && text_[position_] != '\n')
    ++position_;
  std::string_view rest = text_.substr(start, position_ - start);
  if (!rest.empty() && rest.back() == '\r') rest.remove_suffix(1);
  if (position_ < text_.size()) {
    ++position_;
    ++line_;
  }
  return rest;
}

}  // namespace segue::plugins
