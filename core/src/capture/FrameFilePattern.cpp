#include "FrameFilePattern.h"

#include <charconv>
#include <system_error>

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

Status checkFrameFiles(const std::filesystem::path& folder, const FrameFilePattern& pattern,
                       std::int64_t frameCount, std::string_view streamName) {
  const Location here{.file = folder.string()};
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    return Status(StatusCode::NotFound, std::string(streamName) + " folder does not exist", here);
  }
  // One pass over the folder counts the frame files without an allocation per frame, so a
  // huge declared frame count costs nothing before it is found to disagree with the disk.
  std::int64_t present = 0;
  std::int64_t beyond = 0;
  std::int64_t firstBeyond = -1;
  std::filesystem::directory_iterator it(folder, error);
  for (; !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    const auto frame = pattern.frameOf(it->path().filename().string());
    if (!frame) continue;
    if (*frame < frameCount) {
      ++present;
    } else {
      ++beyond;
      if (firstBeyond < 0 || *frame < firstBeyond) firstBeyond = *frame;
    }
  }
  if (error) {
    return Status(StatusCode::IoError,
                  "cannot list the " + std::string(streamName) + " folder: " + error.message(),
                  here);
  }
  if (present < frameCount) {
    // The first gap: at most present + 1 probes, each a file that the listing showed.
    std::int64_t missing = 0;
    while (missing < frameCount &&
           std::filesystem::exists(folder / pattern.fileName(missing), error)) {
      ++missing;
    }
    return Status(
        StatusCode::NotFound,
        std::string(streamName) + " frame file " + pattern.fileName(missing) +
            " is missing; capture.json declares " + std::to_string(frameCount) +
            " frames, the folder holds " + std::to_string(present) + " of them",
        Location{.file = (folder / pattern.fileName(missing)).string(), .frame = missing});
  }
  if (beyond > 0) {
    return Status(StatusCode::Malformed,
                  "the folder holds " + std::to_string(beyond) + " " + std::string(streamName) +
                      " frame file(s) beyond " + "the " + std::to_string(frameCount) +
                      " frames capture.json declares (first: " + pattern.fileName(firstBeyond) +
                      ")",
                  here);
  }
  return Status::ok();
}

}  // namespace segue
