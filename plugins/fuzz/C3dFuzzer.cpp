// C3D: parse the bytes (header, parameters, points), then the conversion to a capture.
#include <span>

#include "C3dReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace segue::plugins;
  const C3dOptions options{.keepTruncated = true};
  auto trial = parseC3d(std::span<const std::uint8_t>(data, size), "fuzz.c3d", options);
  if (trial && trial->frames * static_cast<std::int64_t>(trial->labels.size()) <= 1 << 20) {
    (void)c3dToCapture(*trial, "fuzz", options);
  }
  return 0;
}
