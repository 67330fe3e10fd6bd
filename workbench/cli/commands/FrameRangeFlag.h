#pragma once
// --frames a:b on the commands that read a capture (import, export, similarity): the capture
// cut to those frames (segue/capture/FrameRange.h).

#include <string>

#include "segue/capture/FrameRange.h"

namespace segue::cli {

inline constexpr const char* kFramesHelp =
    "Only frames first:last of the capture, inclusive (also first: and :last) [default: all]";

// `capture` itself when `text` is empty.
inline Result<Capture> withFrames(Capture capture, const std::string& text,
                                  const std::string& flag = "--frames") {
  if (text.empty()) return capture;
  auto range = parseFrameRange(text, capture.frameCount(), flag);
  if (!range) return range.status();
  return captureFrames(capture, *range);
}

}  // namespace segue::cli
