#pragma once
// The host side of the plugin API: loads plugin libraries from a search path, keeps what they
// register, and reports every library that could not be used and why.
//
// Libraries found by discoverFrom() are loaded on demand, in their search order, only until
// one answers the question asked (an importer that claims a file, a named exporter), so a
// command that opens a CSV never pays for the point-cloud plugin's PCL and VTK libraries. What
// the registry answers is the same as if every library had been loaded first: the first
// claimer in search order. Listing everything (plugins(), importers(), failures()) loads the
// rest.

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "segue/plugin/PluginApi.h"

namespace segue {

// A plugin that registered successfully.
struct LoadedPlugin {
  std::string name;
  std::string version;
  std::string description;
  std::filesystem::path library;       // empty for a plugin compiled into the program
  std::vector<std::string> importers;  // names of what it registered
  std::vector<std::string> exporters;
  std::vector<std::string> metrics;
};

// A library that was found but not used: missing entry point, wrong API version, dlopen
// error, registration threw, duplicate name.
struct PluginFailure {
  std::filesystem::path library;
  std::string reason;
};

class PluginRegistry {
 public:
  PluginRegistry() = default;
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  // Loads every shared library (*.so) in each folder, in order; folders that do not exist are
  // skipped. Failures are recorded, never thrown. A plugin name already loaded is skipped.
  void loadFrom(const std::vector<std::filesystem::path>& folders);
  // Finds the libraries loadFrom() would load, in the same order, and loads them only when a
  // lookup needs them.
  void discoverFrom(const std::vector<std::filesystem::path>& folders);
  // Libraries found but not loaded yet.
  std::size_t pendingLibraries() const;
  // One library. The Status also goes to failures() when it is not Ok.
  Status loadLibrary(const std::filesystem::path& library);
  // A plugin compiled into the program (tests, the host's own formats).
  Status addBuiltIn(const SeguePluginDescriptor& descriptor);

  // These load every pending library first.
  const std::vector<LoadedPlugin>& plugins() const;
  const std::vector<PluginFailure>& failures() const;
  const std::vector<std::shared_ptr<const CaptureImporter>>& importers() const;
  const std::vector<std::shared_ptr<const CaptureExporter>>& exporters() const;
  const std::vector<std::shared_ptr<const PoseMetric>>& metrics() const;

  const std::vector<std::filesystem::path>& searchedFolders() const { return searched_; }

  const CaptureImporter* importer(std::string_view name) const;
  const CaptureExporter* exporter(std::string_view name) const;
  const PoseMetric* metric(std::string_view name) const;
  // The first importer whose canOpen() accepts the path; null when none does.
  const CaptureImporter* importerFor(const std::filesystem::path& path) const;
  // The first exporter listing the path's extension; null when none does.
  const CaptureExporter* exporterFor(const std::filesystem::path& path) const;

  // Opens with the importer that claims the path (or the named one). An importer that throws
  // becomes a Status; the path must exist.
  Result<Capture> open(const std::filesystem::path& path, const PluginOptions& options = {},
                       std::string_view importerName = {}) const;
  // Streams a live source (openni2://<URI>) with the importer that claims it, for a preview or a
  // live person; NotFound naming the source when no importer does.
  Result<std::unique_ptr<LivePreview>> openPreview(const std::string& source,
                                                   const PluginOptions& options = {}) const;
  // Writes with the exporter for the path's extension (or the named one).
  Status write(const Capture& capture, const SkeletonTrack* track,
               const std::filesystem::path& path, const PluginOptions& options = {},
               std::string_view exporterName = {}) const;

 private:
  // Loading on demand changes when work is done, not what the registry answers: the loaded
  // state is mutable and guarded by loading_.
  Status loadLibraryLocked(const std::filesystem::path& library) const;
  Status registerDescriptor(const SeguePluginDescriptor* descriptor,
                            const std::filesystem::path& library) const;
  Status fail(const std::filesystem::path& library, Status status) const;
  // Loads the next pending library; false when none is left.
  bool loadNextPending() const;
  void loadAllPending() const;
  // Runs find over what is loaded, then after each further library, until it returns non-null.
  template <typename Find>
  auto findLoading(Find find) const -> decltype(find());

  mutable std::recursive_mutex loading_;
  mutable std::vector<std::filesystem::path> pending_;  // in load order, next first
  mutable std::size_t nextPending_ = 0;
  mutable std::vector<LoadedPlugin> plugins_;
  mutable std::vector<PluginFailure> failures_;
  std::vector<std::filesystem::path> searched_;
  mutable std::vector<std::shared_ptr<const CaptureImporter>> importers_;
  mutable std::vector<std::shared_ptr<const CaptureExporter>> exporters_;
  mutable std::vector<std::shared_ptr<const PoseMetric>> metrics_;
};

// Where plugins are looked for, in order: the folders of SEGUE_PLUGIN_PATH (colon-separated),
// <executable folder>/../lib/segue/plugins, and, for programs in the build tree, its plugin
// folder.
std::vector<std::filesystem::path> defaultPluginSearchPath();

// The program's registry (the CLI's and the GUI's): the libraries of defaultPluginSearchPath(),
// each loaded when a lookup first needs it.
PluginRegistry& processPluginRegistry();

// Makes openCapture() consult processPluginRegistry() for anything the native reader does not
// open. Cheap: plugins are loaded when such a file is opened, and only until one claims it.
void installPluginCaptureOpener();

}  // namespace segue
