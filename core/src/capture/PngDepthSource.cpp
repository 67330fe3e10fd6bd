#include "PngDepthSource.h"

#include <system_error>

#include "segue/capture/NativeFormat.h"

namespace segue {

Result<std::shared_ptr<const PngDepthSource>> PngDepthSource::open(std::filesystem::path folder,
                                                                   FrameFilePattern pattern,
                                                                   Intrinsics intrinsics,
                                                                   std::int64_t frameCount) {
  SEGUE_RETURN_IF_ERROR(checkFrameFiles(folder, pattern, frameCount, "depth"));
  return std::shared_ptr<const PngDepthSource>(
      new PngDepthSource(std::move(folder), std::move(pattern), intrinsics, frameCount));
}

Result<DepthFrame> PngDepthSource::read(std::int64_t frame) const {
  if (frame < 0 || frame >= frameCount_) {
    return Status(
        StatusCode::InvalidArgument,
        "frame " + std::to_string(frame) + " is outside 0.." + std::to_string(frameCount_ - 1),
        Location{.file = folder_.string()});
  }
  auto depth = readDepthPng(framePath(frame), intrinsics_);
  if (!depth) {
    Status status = depth.status();
    return status.within(Location{.frame = frame});
  }
  return depth;
}

}  // namespace segue
