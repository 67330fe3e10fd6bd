#pragma once
// The colour stream of a native capture: one 8-bit RGB PNG per frame in a folder, decoded on
// demand. Opening checks that every frame's file is present (without reading any).

#include <filesystem>
#include <memory>

#include "FrameFilePattern.h"
#include "segue/capture/Capture.h"

namespace segue {

class PngColourSource final : public ColourSource {
 public:
  static Result<std::shared_ptr<const PngColourSource>> open(std::filesystem::path folder,
                                                             FrameFilePattern pattern, int width,
                                                             int height, std::int64_t frameCount);

  std::int64_t frameCount() const override { return frameCount_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  // Thread-safe: each call opens and decodes its own file.
  Result<ColourFrame> read(std::int64_t frame) const override;
  std::string describe() const override { return folder_.string(); }

 private:
  PngColourSource(std::filesystem::path folder, FrameFilePattern pattern, int width, int height,
                  std::int64_t frameCount)
      : folder_(std::move(folder)),
        pattern_(std::move(pattern)),
        width_(width),
        height_(height),
        frameCount_(frameCount) {}

  std::filesystem::path folder_;
  FrameFilePattern pattern_;
  int width_;
  int height_;
  std::int64_t frameCount_;
};

}  // namespace segue
