#pragma once
// A tiny native capture of flat depth frames (80 x 60, frame f all at firstMillimetres +
// f * stepMillimetres): what the live-device tests play through the virtual camera, small
// enough to record in a second and distinct frame by frame. With colour, frame f also has a
// 40 x 30 colour image of one colour, flatColour(f), registered to the depth when asked.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "segue/capture/NativeFormat.h"

namespace segue::test {

// Red steps by 40 per frame (mod 256); green and blue stay 100 and 200.
inline std::array<std::uint8_t, 3> flatColour(int frame) {
  return {static_cast<std::uint8_t>((frame * 40) % 256), 100, 200};
}

inline Status writeFlatDepthCapture(const std::filesystem::path& folder, int frames,
                                    std::uint16_t firstMillimetres, std::uint16_t stepMillimetres,
                                    bool withColour = false, bool registered = false) {
  const Intrinsics intrinsics{
      .width = 80, .height = 60, .fx = 70.0, .fy = 70.0, .cx = 40.0, .cy = 30.0};
  std::vector<DepthFrame> depth;
  for (int f = 0; f < frames; ++f) {
    depth.emplace_back(intrinsics, std::vector<std::uint16_t>(
                                       80 * 60, static_cast<std::uint16_t>(firstMillimetres +
                                                                           f * stepMillimetres)));
  }
  Capture capture("played", 30.0);
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(intrinsics, std::move(depth)));
  if (withColour) {
    std::vector<ColourFrame> colour;
    for (int f = 0; f < frames; ++f) {
      ColourFrame image(40, 30);
      const auto rgb = flatColour(f);
      for (std::size_t i = 0; i < image.byteSize(); ++i)
        image.rgb()[i] = rgb[i % 3];
      colour.push_back(std::move(image));
    }
    capture.setColourSource(std::make_shared<InMemoryColourSource>(std::move(colour)), registered);
  }
  return writeNativeCapture(capture, folder);
}

}  // namespace segue::test
