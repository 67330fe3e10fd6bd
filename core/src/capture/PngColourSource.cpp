#include "PngColourSource.h"

#include "segue/capture/NativeFormat.h"

namespace segue {

Result<std::shared_ptr<const PngColourSource>> PngColourSource::open(std::filesystem::path folder,
                                                                     FrameFilePattern pattern,
                                                                     int width, int height,
                                                                     std::int64_t frameCount) {
  SEGUE_RETURN_IF_ERROR(checkFrameFiles(folder, pattern, frameCount, "colour"));
  return std::shared_ptr<const PngColourSource>(
      new PngColourSource(std::move(folder), std::move(pattern), width, height, frameCount));
}

Result<ColourFrame> PngColourSource::read(std::int64_t frame) const {
  if (frame < 0 || frame >= frameCount_) {
    return Status(
        StatusCode::InvalidArgument,
        "frame " + std::to_string(frame) + " is outside 0.." + std::to_string(frameCount_ - 1),
        Location{.file = folder_.string()});
  }
  auto colour = readColourPng(folder_ / pattern_.fileName(frame), width_, height_);
  if (!colour) {
    Status status = colour.status();
    return status.within(Location{.frame = frame});
  }
  return colour;
}

}  // namespace segue
