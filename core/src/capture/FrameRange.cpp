#include "segue/capture/FrameRange.h"

#include <algorithm>
#include <charconv>

namespace segue {
namespace {

// The frames [first, first + count) of another source (a DepthSource or a ColourSource and the
// frames it reads).
template <typename Source, typename Frame>
class SourceRange : public Source {
 public:
  SourceRange(std::shared_ptr<const Source> base, std::int64_t first, std::int64_t count)
      : base_(std::move(base)), first_(first), count_(count) {}
  std::int64_t frameCount() const override { return count_; }
  std::string describe() const override {
    return "frames " + std::to_string(first_) + ".." + std::to_string(first_ + count_ - 1) +
           " of " + base_->describe();
  }

 protected:
  // The base's frame, or why there is none.
  Result<Frame> readFrame(std::int64_t frame) const {
    if (frame < 0 || frame >= count_) {
      return Status(StatusCode::InvalidArgument, "frame " + std::to_string(frame) +
                                                     " is outside the range's " +
                                                     std::to_string(count_) + " frames");
    }
    return base_->read(first_ + frame);
  }

  std::shared_ptr<const Source> base_;
  std::int64_t first_;
  std::int64_t count_;
};

class DepthRange final : public SourceRange<DepthSource, DepthFrame> {
 public:
  using SourceRange::SourceRange;
  Intrinsics intrinsics() const override { return base_->intrinsics(); }
  Result<DepthFrame> read(std::int64_t frame) const override { return readFrame(frame); }
};

class ColourRange final : public SourceRange<ColourSource, ColourFrame> {
 public:
  using SourceRange::SourceRange;
  int width() const override { return base_->width(); }
  int height() const override { return base_->height(); }
  Result<ColourFrame> read(std::int64_t frame) const override { return readFrame(frame); }
};

bool parseIndex(std::string_view text, std::int64_t& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

}  // namespace

Result<FrameRange> parseFrameRange(std::string_view text, std::int64_t frameCount,
                                   const std::string& flag) {
  const auto bad = [&](const std::string& why) {
    return Status(StatusCode::InvalidArgument,
                  flag + " " + std::string(text) + ": " + why + " (the capture has frames 0.." +
                      std::to_string(frameCount - 1) + "; give first:last, first: or :last)");
  };
  FrameRange range{0, frameCount - 1};
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) {
    if (!parseIndex(text, range.first)) return bad("not a frame number");
    range.last = range.first;
  } else {
    const std::string_view first = text.substr(0, colon);
    const std::string_view last = text.substr(colon + 1);
    if (!first.empty() && !parseIndex(first, range.first)) return bad("not a frame number");
    if (!last.empty() && !parseIndex(last, range.last)) return bad("not a frame number");
  }
  if (range.first < 0 || range.last < range.first) return bad("the range is empty");
  if (range.last >= frameCount) return bad("the range ends past the last frame");
  return range;
}

Result<Capture> captureFrames(const Capture& capture, FrameRange range) {
  const std::int64_t frames = capture.frameCount();
  if (range.first < 0 || range.last < range.first || range.last >= frames) {
    return Status(StatusCode::InvalidArgument,
                  "frames " + std::to_string(range.first) + ".." + std::to_string(range.last) +
                      " are not a range of the capture's " + std::to_string(frames) + " frames",
                  {.file = capture.name()});
  }
  Capture cut(capture.name(), capture.fps());
  cut.setSourcePath(capture.sourcePath());
  if (capture.hasDepth()) {
    const std::int64_t count =
        std::min(range.count(), capture.depthSource()->frameCount() - range.first);
    if (count > 0) {
      cut.setDepthSource(
          std::make_shared<DepthRange>(capture.sharedDepthSource(), range.first, count),
          capture.cache() != nullptr ? capture.cache()->budgetBytes()
                                     : Capture::kDefaultCacheBytes);
    }
  }
  if (capture.hasColour()) {
    const std::int64_t count =
        std::min(range.count(), capture.colourSource()->frameCount() - range.first);
    if (count > 0) {
      cut.setColourSource(
          std::make_shared<ColourRange>(capture.sharedColourSource(), range.first, count),
          capture.colourRegisteredToDepth());
    }
  }
  for (const SkeletonTrack& track : capture.tracks()) {
    SkeletonTrack part(track.name(), track.role(), track.jointSetPtr());
    const std::int64_t last = std::min(range.last, track.frameCount() - 1);
    if (range.first <= last) {
      part.reserve(last - range.first + 1);
      const double start = track.timestamp(range.first);
      for (std::int64_t f = range.first; f <= last; ++f) {
        part.appendFrame(track.timestamp(f) - start, track.positions(f), track.states(f),
                         track.confidences(f));
      }
    }
    cut.addTrack(std::move(part));
  }
  for (const FrameMarker& marker : capture.markers()) {
    if (marker.frame >= range.first && marker.frame <= range.last)
      cut.markers().push_back({marker.frame - range.first, marker.label});
  }
  for (const FrameSegment& segment : capture.segments()) {
    if (segment.last < range.first || segment.first > range.last) continue;
    cut.segments().push_back({std::max(segment.first, range.first) - range.first,
                              std::min(segment.last, range.last) - range.first, segment.label});
  }
  for (const std::string& note : capture.notes())
    cut.addNote(note);
  cut.addNote("frames " + std::to_string(range.first) + ".." + std::to_string(range.last) + " of " +
              std::to_string(frames));
  return cut;
}

}  // namespace segue
