// ONI container scan, then decoding of every depth frame (bounded), and the 16z decoder alone.
#include "FuzzInput.h"
#include "OniRecording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace segue::plugins;
  std::vector<std::uint16_t> out;
  (void)decodeDepth16zWithTable(data, size, out, 4096);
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
  return 0;
}
