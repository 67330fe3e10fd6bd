// BVH: parse, then forward kinematics and conversion of whatever parsed.
#include <string_view>

#include "BvhReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace segue;
  using namespace segue::plugins;
  auto bvh = parseBvh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.bvh");
  if (bvh && bvh->frameCount <= 64 && bvh->joints.size() <= 256) {
    (void)bvhToCapture(*bvh, {}, "fuzz");
  }
  return 0;
}
