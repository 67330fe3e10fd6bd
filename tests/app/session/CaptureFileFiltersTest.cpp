// The import dialog's filters list every file format the build's importer plugins read.

#include <gtest/gtest.h>

#include <algorithm>

#include "segue/plugin/PluginRegistry.h"
#include "session/CaptureFileFilters.h"

namespace segue::app {
namespace {

TEST(CaptureFileFilters, EveryImporterOfTheBuildIsOffered) {
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  ASSERT_TRUE(registry.failures().empty()) << registry.failures().front().reason;
  const QStringList filters = captureFileFilters(registry);
  ASSERT_GE(filters.size(), 3);
  // First the union, last everything.
  EXPECT_TRUE(filters.front().startsWith(QStringLiteral("Every capture format (")));
  EXPECT_EQ(filters.back(), QStringLiteral("All files (*)"));
  for (const char* pattern : {"*.bvh", "*.csv", "*.pcd", "*.ply", "*.oni", "*.raw", "*.txt"}) {
    EXPECT_TRUE(filters.front().contains(QString::fromLatin1(pattern))) << pattern;
  }
  // One filter per importer that reads files, each naming what it is.
  int fileImporters = 0;
  for (const auto& importer : registry.importers()) {
    bool readsFiles = false;
    for (const std::string& extension : importer->extensions())
      readsFiles = readsFiles || (extension != "/" && !extension.empty());
    if (!readsFiles) continue;
    ++fileImporters;
    const QString label = QString::fromStdString(importer->description()) + QStringLiteral(" (");
    EXPECT_TRUE(std::any_of(filters.begin(), filters.end(), [&label](const QString& filter) {
      return filter.startsWith(label);
    })) << importer->name();
  }
  EXPECT_EQ(filters.size(), fileImporters + 2);
}

}  // namespace
}  // namespace segue::app
