#pragma once
// The depth stream of a native capture: one 16-bit PNG per frame in a folder, decoded on
// demand. Opening checks that every frame's file is present (without reading any), so a
// capture of any length opens in constant memory and a missing frame is reported at once.

#include <filesystem>
#include <memory>

#include "FrameFilePattern.h"
#include "segue/capture/Capture.h"

namespace segue {

class PngDepthSource final : public DepthSource {
 public:
  static Result<std::shared_ptr<const PngDepthSource>> open(std::filesystem::path folder,
                                                            FrameFilePattern pattern,
                                                            Intrinsics intrinsics,
                                                            std::int64_t frameCount);

  std::int64_t frameCount() const override { return frameCount_; }
  Intrinsics intrinsics() const override { return intrinsics_; }
  // Thread-safe: each call opens and decodes its own file and touches no shared state.
  Result<DepthFrame> read(std::int64_t frame) const override;
  std::string describe() const override { return folder_.string(); }

  std::filesystem::path framePath(std::int64_t frame) const {
    return folder_ / pattern_.fileName(frame);
  }

 private:
  PngDepthSource(std::filesystem::path folder, FrameFilePattern pattern, Intrinsics intrinsics,
                 std::int64_t frameCount)
      : folder_(std::move(folder)),
        pattern_(std::move(pattern)),
        intrinsics_(intrinsics),
        frameCount_(frameCount) {}

  std::filesystem::path folder_;
  FrameFilePattern pattern_;
  Intrinsics intrinsics_;
  std::int64_t frameCount_;
};

}  // namespace segue
