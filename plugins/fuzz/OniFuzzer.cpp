// ONI container scan, then decoding of the first depth and colour frames (bounded), the 16z
// decoder alone and the colour decoder (raw and JPEG) alone.
#include "FuzzInput.h"
#include "OniRecording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace segue::plugins;
  std::vector<std::uint16_t> out;
  (void)decodeDepth16zWithTable(data, size, out, 4096);
  (void)decodeColourFrame({data, size}, true, 200, 64, 48);
  (void)decodeColourFrame({data, size}, false, 201, 8, 4);
  auto recording = scanOniFile(segue::fuzz::writeInput(data, size, "fuzz.oni"));
  if (!recording) return 0;
  const OniStream& depth = *recording->depth();
  if (static_cast<std::uint64_t>(depth.width) * static_cast<std::uint64_t>(depth.height) >
      (1U << 22U)) {
    return 0;  // a real resolution, not a fuzzed one, bounds the work per input
  }
  const auto k =
      intrinsicsFromFieldOfView(depth.width, depth.height, depth.horizontalFov, depth.verticalFov);
  for (std::size_t f = 0; f < depth.frames.size() && f < 8; ++f) {
    (void)readOniDepthFrame(*recording, depth, static_cast<std::int64_t>(f), k);
  }
  if (const OniStream* colour = recording->colour();
      colour != nullptr &&
      static_cast<std::uint64_t>(colour->width) * static_cast<std::uint64_t>(colour->height) <=
          (1U << 22U)) {
    for (std::size_t f = 0; f < colour->frames.size() && f < 8; ++f) {
      (void)readOniColourFrame(*recording, *colour, static_cast<std::int64_t>(f));
    }
  }
  return 0;
}
