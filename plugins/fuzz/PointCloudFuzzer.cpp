// PCD and PLY: Segue's header checks, then PCL's readers on whatever passes them.
#include "FuzzInput.h"
#include "PointCloudSequence.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace segue::plugins;
  (void)readPointCloudFile(segue::fuzz::writeInput(data, size, "fuzz.pcd"));
  (void)readPointCloudFile(segue::fuzz::writeInput(data, size, "fuzz.ply"));
  return 0;
}
