// A depth folder's intrinsics file and a raw frame of the size it declares.
#include "DepthImageFolder.h"
#include "FuzzInput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace segue::plugins;
  const auto file = segue::fuzz::writeInput(data, size, "intrinsics.txt");
  DepthFolderSettings settings;
  settings.intrinsics = segue::Intrinsics{4, 2, 3, 3, 1.5, 0.5};
  if (auto read = readIntrinsicsFile(file, settings)) settings = *read;
  if (static_cast<std::size_t>(settings.intrinsics.width) * settings.intrinsics.height * 2U ==
      size) {
    (void)readRawDepth(file, settings.intrinsics);
  }
  return 0;
}
