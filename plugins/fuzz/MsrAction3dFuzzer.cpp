// MSR Action3D skeleton file (x y z c lines, 20 a frame).
#include "FuzzInput.h"
#include "MsrAction3dReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = segue::fuzz::writeInput(data, size, "a01_s01_e01_skeleton3D.txt");
  (void)segue::plugins::readMsrAction3d(file);
  return 0;
}
