// UTKinect joints file with an action label file made of the same bytes.
#include "FuzzInput.h"
#include "UtKinectReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto joints = segue::fuzz::writeInput(data, size, "joints_s01_e01.txt");
  (void)segue::fuzz::writeInput(data, size, "actionLabel.txt");
  (void)segue::plugins::readUtKinect(joints);
  return 0;
}
