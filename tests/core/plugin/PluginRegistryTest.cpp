#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "TestPaths.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/session/Session.h"

namespace segue {
namespace {

const std::filesystem::path kFixtures = SEGUE_FIXTURE_PLUGIN_DIR;

const PluginFailure* failureFor(const PluginRegistry& registry, const std::string& fileName) {
  for (const auto& failure : registry.failures()) {
    if (failure.library.filename() == fileName) return &failure;
  }
  return nullptr;
}

// Found libraries load only when a lookup needs them, and the answers are those of loading
// everything first: the good plugin (first in order) claims .lines files with the other three
// still unloaded; a file nobody claims loads the rest and records their failures.
TEST(PluginRegistry, LoadsLibrariesOnlyWhenALookupNeedsThem) {
  PluginRegistry registry;
  registry.discoverFrom({kFixtures});
  EXPECT_EQ(registry.pendingLibraries(), 4U);
  EXPECT_EQ(registry.searchedFolders().size(), 1U);

  const CaptureImporter* lines = registry.importerFor("take.lines");
  ASSERT_NE(lines, nullptr);
  EXPECT_EQ(lines->name(), "test_lines");
  EXPECT_EQ(registry.pendingLibraries(), 3U);
  EXPECT_NE(registry.exporterFor("out.lines"), nullptr);
  EXPECT_NE(registry.metric("test_max_joint_distance"), nullptr);
  EXPECT_EQ(registry.pendingLibraries(), 3U);

  EXPECT_EQ(registry.importerFor("take.unknown"), nullptr);
  EXPECT_EQ(registry.pendingLibraries(), 0U);
  EXPECT_EQ(registry.plugins().size(), 1U);
  EXPECT_EQ(registry.failures().size(), 3U);
  EXPECT_EQ(registry.importerFor("again.lines"), lines);
}

// Listing what is there loads everything, as loadFrom() does.
TEST(PluginRegistry, ListingLoadsEveryFoundLibrary) {
  PluginRegistry discovered;
  discovered.discoverFrom({kFixtures});
  PluginRegistry loaded;
  loaded.loadFrom({kFixtures});
  EXPECT_EQ(loaded.pendingLibraries(), 0U);
  ASSERT_EQ(discovered.importers().size(), loaded.importers().size());
  EXPECT_EQ(discovered.pendingLibraries(), 0U);
  EXPECT_EQ(discovered.failures().size(), loaded.failures().size());
}

TEST(PluginRegistry, LoadsTheGoodPluginAndReportsEveryBadOne) {
  test::ScratchDir scratch("plugins");
  // A file that only looks like a library: dlopen must fail and be reported.
  std::ofstream(scratch / "garbage.so") << "this is not an ELF file";
  PluginRegistry registry;
  registry.loadFrom({kFixtures, scratch.path(), scratch / "absent"});

  ASSERT_EQ(registry.plugins().size(), 1U);
  const LoadedPlugin& good = registry.plugins().front();
  EXPECT_EQ(good.name, "test_good");
  EXPECT_EQ(good.version, "2.5");
  EXPECT_EQ(good.library, kFixtures / "good_plugin.so");
  EXPECT_EQ(good.importers, std::vector<std::string>{"test_lines"});
  EXPECT_EQ(good.exporters, std::vector<std::string>{"test_lines_writer"});
  EXPECT_EQ(good.metrics, std::vector<std::string>{"test_max_joint_distance"});
  EXPECT_EQ(registry.searchedFolders().size(), 2U);  // the absent folder is skipped

  ASSERT_EQ(registry.failures().size(), 4U);
  const auto* noEntry = failureFor(registry, "no_entry_plugin.so");
  ASSERT_NE(noEntry, nullptr);
  EXPECT_NE(noEntry->reason.find("no segue_plugin_descriptor entry point"), std::string::npos);
  const auto* future = failureFor(registry, "wrong_version_plugin.so");
  ASSERT_NE(future, nullptr);
  // The fixture claims a version 98 past this build's.
  const std::string claimed = "plugin API version " + std::to_string(kPluginApiVersion + 98) +
                              ", this program has " + std::to_string(kPluginApiVersion);
  EXPECT_NE(future->reason.find(claimed), std::string::npos) << future->reason;
  const auto* throwing = failureFor(registry, "throwing_plugin.so");
  ASSERT_NE(throwing, nullptr);
  EXPECT_NE(throwing->reason.find("sensor SDK not found"), std::string::npos);
  const auto* garbage = failureFor(registry, "garbage.so");
  ASSERT_NE(garbage, nullptr);
  EXPECT_NE(garbage->reason.find("cannot load"), std::string::npos);

  // Nothing of the throwing plugin stayed behind.
  EXPECT_EQ(registry.importer("test_never"), nullptr);
  EXPECT_EQ(registry.importers().size(), 1U);
}

TEST(PluginRegistry, ImportsExportsAndMeasuresThroughALoadedPlugin) {
  test::ScratchDir scratch("plugins-io");
  PluginRegistry registry;
  ASSERT_TRUE(registry.loadLibrary(kFixtures / "good_plugin.so").isOk());
  const auto input = scratch / "walk.lines";
  std::ofstream(input) << "0.1 -0.5 2\n0.2 -0.5 2.5\n";

  EXPECT_EQ(registry.importerFor(input), registry.importer("test_lines"));
  EXPECT_EQ(registry.importerFor(scratch / "walk.csv"), nullptr);
  PluginOptions options;
  options.set("scale", "2");
  auto capture = registry.open(input, options);
  ASSERT_TRUE(capture) << capture.status().describe();
  ASSERT_EQ(capture->frameCount(), 2);
  const int head = *JointSet::kinectV1().indexOf("Head");
  EXPECT_FLOAT_EQ(capture->tracks()[0].position(1, head).z(), 5.0F);

  // An option the importer does not take (a typo) is refused, naming the ones it takes.
  PluginOptions typo;
  typo.set("scael", "2");
  const auto refused = registry.open(input, typo);
  ASSERT_FALSE(refused.isOk());
  EXPECT_EQ(refused.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(refused.status().message().find("takes no option 'scael' (it takes: scale)"),
            std::string::npos)
      << refused.status().describe();

  PluginOptions badScale;
  badScale.set("scale", "two");
  auto badOption = registry.open(input, badScale);
  ASSERT_FALSE(badOption);
  EXPECT_EQ(badOption.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(badOption.status().message().find("option scale"), std::string::npos);

  const auto output = scratch / "copy.lines";
  ASSERT_TRUE(registry.write(*capture, nullptr, output).isOk());
  auto again = registry.open(output);
  ASSERT_TRUE(again);
  EXPECT_FLOAT_EQ(again->tracks()[0].position(0, head).x(), 0.2F);

  const PoseMetric* metric = registry.metric("test_max_joint_distance");
  ASSERT_NE(metric, nullptr);
  auto distance = metric->distance(JointSet::kinectV1(), capture->tracks()[0].positions(0),
                                   capture->tracks()[0].positions(1));
  ASSERT_TRUE(distance);
  EXPECT_NEAR(*distance, std::sqrt(0.2 * 0.2 + 1.0 * 1.0), 1e-6);

  auto unknown = registry.open(scratch / "nothing.xyz");
  EXPECT_EQ(unknown.status().code(), StatusCode::NotFound);
  std::ofstream(scratch / "other.xyz") << "1";
  EXPECT_EQ(registry.open(scratch / "other.xyz").status().code(), StatusCode::Unsupported);
  EXPECT_EQ(registry.write(*capture, nullptr, scratch / "x.bvh").code(), StatusCode::Unsupported);
}

TEST(PluginRegistry, SamePluginTwiceIsReportedNotLoadedAgain) {
  PluginRegistry registry;
  ASSERT_TRUE(registry.loadLibrary(kFixtures / "good_plugin.so").isOk());
  const Status second = registry.loadLibrary(kFixtures / "good_plugin.so");
  EXPECT_FALSE(second.isOk());
  EXPECT_NE(second.message().find("already loaded"), std::string::npos);
  EXPECT_EQ(registry.plugins().size(), 1U);
}

TEST(PluginRegistry, SearchPathStartsWithTheEnvironmentVariable) {
  ::setenv("SEGUE_PLUGIN_PATH", "/tmp/segue-a:/tmp/segue-b", 1);
  const auto path = defaultPluginSearchPath();
  ::unsetenv("SEGUE_PLUGIN_PATH");
  ASSERT_GE(path.size(), 3U);
  EXPECT_EQ(path[0], "/tmp/segue-a");
  EXPECT_EQ(path[1], "/tmp/segue-b");
  // Then the install layout beside the executable.
  const auto executable = std::filesystem::read_symlink("/proc/self/exe");
  EXPECT_EQ(path[2], std::filesystem::weakly_canonical(executable.parent_path() / ".." / "lib" /
                                                       "segue" / "plugins"));
}

TEST(PluginRegistry, OpenCaptureHookUsesTheProcessRegistry) {
  test::ScratchDir scratch("plugins-hook");
  ::setenv("SEGUE_PLUGIN_PATH", kFixtures.c_str(), 1);
  installPluginCaptureOpener();
  const auto input = scratch / "one.lines";
  std::ofstream(input) << "0 0 1\n";
  ASSERT_TRUE(captureOpenerHook());
  auto opened = captureOpenerHook()(input, Capture::kDefaultCacheBytes);
  ASSERT_TRUE(opened.has_value());
  ASSERT_TRUE(opened->isOk()) << opened->status().describe();
  EXPECT_EQ((*opened)->frameCount(), 1);
  // A path no importer claims is left to the caller (nullopt), not turned into an error.
  EXPECT_FALSE(captureOpenerHook()(scratch / "one.unknown", 0).has_value());
  ::unsetenv("SEGUE_PLUGIN_PATH");
}

}  // namespace
}  // namespace segue
