#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>

#include "TestPaths.h"
#include "segue/plugin/PluginRegistry.h"

namespace segue {
namespace {

// Every file of tests/data/bad/<importer>/ (see make_plugin_bad_inputs.py there) goes through
// that importer as loaded by the program: each must give a Status that names the file and says
// what was wrong, and nothing may crash. A capture that opens lazily must fail on its frames.
TEST(BadInput, EveryMalformedFileIsDiagnosedByItsImporter) {
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  const auto root = test::testDataDir() / "bad";
  std::size_t checked = 0;
  std::vector<std::string> covered;
  for (const auto& folder : std::filesystem::directory_iterator(root)) {
    if (!folder.is_directory()) continue;
    const CaptureImporter* importer = registry.importer(folder.path().filename().string());
    if (importer == nullptr) continue;  // other areas' bad files (PNG, JSON)
    covered.push_back(importer->name());
    const auto extensions = importer->extensions();
    for (const auto& entry : std::filesystem::directory_iterator(folder.path())) {
      std::string extension = entry.path().extension().string();
      std::transform(extension.begin(), extension.end(), extension.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (std::find(extensions.begin(), extensions.end(), extension) == extensions.end()) {
        continue;  // a companion file (a .joints mapping)
      }
      SCOPED_TRACE(entry.path().string());
      ++checked;
      auto opened = registry.open(entry.path(), {}, importer->name());
      Status failure = opened.status();
      if (opened) {
        // Lazily read formats: the problem shows when the frames are read.
        failure = opened->validate();
        for (std::int64_t f = 0; failure.isOk() && f < opened->frameCount(); ++f) {
          if (opened->hasDepth()) failure = opened->depthFrame(f).status();
          if (failure.isOk() && opened->hasColour()) failure = opened->colourFrame(f).status();
        }
      }
      ASSERT_FALSE(failure.isOk()) << "accepted a malformed file";
      EXPECT_FALSE(failure.message().empty());
      // The file, or its companion of the same name (a .joints mapping) when that is at fault.
      EXPECT_NE(failure.describe().find(entry.path().stem().string() + "."), std::string::npos)
          << "diagnostic does not name the file: " << failure.describe();
      std::cout << entry.path().parent_path().filename().string() << "/"
                << entry.path().filename().string() << ": " << failure.describe() << "\n";
    }
  }
  std::sort(covered.begin(), covered.end());
  EXPECT_EQ(covered, (std::vector<std::string>{"bvh", "c3d", "column_csv", "kinect_csv",
                                               "msr_action3d", "msrc12", "ntu_skeleton", "oni",
                                               "point_cloud", "raw_depth", "utkinect"}));
  EXPECT_GE(checked, 87U);
}

}  // namespace
}  // namespace segue
