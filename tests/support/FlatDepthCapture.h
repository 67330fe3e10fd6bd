#pragma once
// A tiny native capture of flat depth frames (80 x 60, frame f all at firstMillimetres +
// f * stepMillimetres): what the live-device tests play through the virtual camera, small
// enough to record in a second and distinct frame by frame.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "segue/capture/NativeFormat.h"

namespace segue::test {

inline Status writeFlatDepthCapture(const std::filesystem::path& folder, int frames,
                                    std::uint16_t firstMillimetres, std::uint16_t stepMillimetres) {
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
  return writeNativeCapture(capture, folder);
}

}  // namespace segue::test
