#pragma once
// The file name of each frame of a stream (depth, colour), from a printf-like pattern such as
// "%06d.png": a prefix, the frame index (optionally zero-padded) and a suffix. Nothing else is
// accepted, so a pattern read from a file can never reach printf.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "segue/util/Status.h"

namespace segue {

class FrameFilePattern {
 public:
  static Result<FrameFilePattern> parse(std::string_view text);

  std::string fileName(std::int64_t frame) const;
  // The frame whose fileName() is exactly `name`, if any ("000001.png" but not "0000001.png").
  std::optional<std::int64_t> frameOf(std::string_view name) const;
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  std::string prefix_;
  std::string suffix_;
  int width_ = 0;  // minimum digits, zero-padded
};

// Every frame file 0..frameCount-1 of a stream ("depth", "colour") is in `folder`, and no file
// beyond them. Lists the folder once without reading any frame, so a huge declared frame count
// costs nothing before it is found to disagree with the disk.
Status checkFrameFiles(const std::filesystem::path& folder, const FrameFilePattern& pattern,
                       std::int64_t frameCount, std::string_view streamName);

}  // namespace segue
