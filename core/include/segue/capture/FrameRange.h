#pragma once
// A range of a capture's frames (`--frames a:b`, the timeline's selection) and the capture cut
// to it: what a researcher exports or imports when only part of a take matters.

#include <cstdint>
#include <string>
#include <string_view>

#include "segue/capture/Capture.h"
#include "segue/util/Status.h"

namespace segue {

// Frames first..last, inclusive.
struct FrameRange {
  std::int64_t first = 0;
  std::int64_t last = 0;
  std::int64_t count() const { return last - first + 1; }
  bool operator==(const FrameRange&) const = default;
};

// "a:b" (inclusive), "a:" (to the end), ":b" (from the start), or "a" (one frame), checked
// against a capture of `frameCount` frames; the message names `flag`.
Result<FrameRange> parseFrameRange(std::string_view text, std::int64_t frameCount,
                                   const std::string& flag = "--frames");

// The frames of `range` as a capture of their own: depth and colour read from the same
// sources (nothing is copied until read), tracks cut with timestamps from 0, markers and
// segments moved to the new frame numbers (those outside dropped, segments clipped). The name
// stays; a note records the range ("frames 120..359 of ...").
Result<Capture> captureFrames(const Capture& capture, FrameRange range);

}  // namespace segue
