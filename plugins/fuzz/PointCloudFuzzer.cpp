// PCD and PLY: Segue's header checks, then PCL's readers on whatever passes them, then the
// depth and colour images of what was read.
#include "FuzzInput.h"
#include "PointCloudSequence.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace segue::plugins;
  const segue::Intrinsics small{
      .width = 32, .height = 24, .fx = 26.0, .fy = 26.0, .cx = 16.0, .cy = 12.0};
  for (const char* name : {"fuzz.pcd", "fuzz.ply"}) {
    auto cloud = readPointCloudFile(segue::fuzz::writeInput(data, size, name));
    if (!cloud) continue;
    (void)cloudToDepth(*cloud, small);
    if (cloud->hasColour()) (void)cloudToColour(*cloud, small);
  }
  return 0;
}
