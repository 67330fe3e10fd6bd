#include "FuzzInput.h"
#include "NtuSkeletonReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)segue::plugins::readNtuSkeleton(segue::fuzz::writeInput(data, size, "fuzz.skeleton"));
  return 0;
}
