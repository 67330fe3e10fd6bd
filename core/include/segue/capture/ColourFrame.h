#pragma once
// A colour image of one frame: 8-bit RGB, row-major from the top-left pixel. The colour camera
// of a Kinect-class sensor is a second camera beside the depth one, so its image has its own
// size and is not registered to the depth pixels unless the device did that while recording.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "segue/util/Status.h"

namespace segue {

class ColourFrame {
 public:
  ColourFrame() = default;
  // `rgb` holds width * height * 3 bytes.
  ColourFrame(int width, int height, std::vector<std::uint8_t> rgb);
  // A black frame of that size.
  ColourFrame(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return rgb_.empty(); }
  std::span<const std::uint8_t> rgb() const { return rgb_; }
  std::span<std::uint8_t> rgb() { return rgb_; }
  // The three bytes of pixel (u, v).
  const std::uint8_t* pixel(int u, int v) const {
    return rgb_.data() + (static_cast<std::size_t>(v) * static_cast<std::size_t>(width_) +
                          static_cast<std::size_t>(u)) *
                             3U;
  }
  std::size_t byteSize() const { return rgb_.size(); }
  // The three bytes of the pixel registered to depth pixel (u, v) of a depth image of
  // `depthWidth` x `depthHeight` (Capture::setColourSource): the one holding the depth pixel's
  // centre, floor((u + 0.5) * width / depthWidth) and likewise for v. (u, v) inside the depth.
  const std::uint8_t* pixelRegisteredTo(int u, int v, int depthWidth, int depthHeight) const;

  bool operator==(const ColourFrame&) const = default;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> rgb_;
};

// Where colour frames come from (a PNG folder, an ONI file, memory). read() is called from
// several threads at once and must be safe for that.
class ColourSource {
 public:
  virtual ~ColourSource() = default;
  virtual std::int64_t frameCount() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual Result<ColourFrame> read(std::int64_t frame) const = 0;
  virtual std::string describe() const = 0;
};

class InMemoryColourSource final : public ColourSource {
 public:
  // Every frame has the first one's size (checked).
  explicit InMemoryColourSource(std::vector<ColourFrame> frames);
  std::int64_t frameCount() const override { return static_cast<std::int64_t>(frames_.size()); }
  int width() const override { return frames_.empty() ? 0 : frames_.front().width(); }
  int height() const override { return frames_.empty() ? 0 : frames_.front().height(); }
  Result<ColourFrame> read(std::int64_t frame) const override;
  std::string describe() const override { return "colour frames in memory"; }

 private:
  std::vector<ColourFrame> frames_;
};

}  // namespace segue
