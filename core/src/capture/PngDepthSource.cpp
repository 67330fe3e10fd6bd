#include "PngDepthSource.h"

#include <system_error>

#include "segue/capture/NativeFormat.h"

namespace segue {

Result<std::shared_ptr<const PngDepthSource>> PngDepthSource::open(std::filesystem::path folder,
                                                                   FrameFilePattern pattern,
                                                                   Intrinsics intrinsics,
                                                                   std::int64_t frameCount) {
  const Location here{.file = folder.string()};
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    return Status(StatusCode::NotFound, "depth folder does not exist", here);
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
    return Status(StatusCode::IoError, "cannot list the depth folder: " + error.message(), here);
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
        "depth frame file " + pattern.fileName(missing) + " is missing; capture.json declares " +
            std::to_string(frameCount) + " frames, the folder holds " + std::to_string(present) +
            " of them",
        Location{.file = (folder / pattern.fileName(missing)).string(), .frame = missing});
  }
  if (beyond > 0) {
    return Status(StatusCode::Malformed,
                  "the folder holds " + std::to_string(beyond) + " depth frame file(s) beyond " +
                      "the " + std::to_string(frameCount) +
                      " frames capture.json declares (first: " + pattern.fileName(firstBeyond) +
                      ")",
                  here);
  }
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
