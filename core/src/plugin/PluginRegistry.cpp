#include "segue/plugin/PluginRegistry.h"

#include <algorithm>
#include <cctype>
#include <exception>

namespace segue {
namespace {

// Collects what one plugin registers so that a plugin that throws halfway adds nothing.
class StagingRegistrar final : public PluginRegistrar {
 public:
  void addImporter(std::shared_ptr<const CaptureImporter> importer) override {
    if (importer) importers.push_back(std::move(importer));
  }
  void addExporter(std::shared_ptr<const CaptureExporter> exporter) override {
    if (exporter) exporters.push_back(std::move(exporter));
  }
  void addMetric(std::shared_ptr<const PoseMetric> metric) override {
    if (metric) metrics.push_back(std::move(metric));
  }

  std::vector<std::shared_ptr<const CaptureImporter>> importers;
  std::vector<std::shared_ptr<const CaptureExporter>> exporters;
  std::vector<std::shared_ptr<const PoseMetric>> metrics;
};

std::string lowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

template <typename Item>
const Item* findByName(const std::vector<std::shared_ptr<const Item>>& items,
                       std::string_view name) {
  for (const auto& item : items) {
    if (item->name() == name) return item.get();
  }
  return nullptr;
}

template <typename Item>
bool anyNameTaken(const std::vector<std::shared_ptr<const Item>>& existing,
                  const std::vector<std::shared_ptr<const Item>>& added, std::string& taken) {
  for (const auto& item : added) {
    if (findByName(existing, item->name()) != nullptr) {
      taken = item->name();
      return true;
    }
  }
  return false;
}

}  // namespace

Status PluginRegistry::fail(const std::filesystem::path& library, Status status) const {
  failures_.push_back({library, status.message()});
  return status;
}

Status PluginRegistry::addBuiltIn(const SeguePluginDescriptor& descriptor) {
  const std::lock_guard lock(loading_);
  return registerDescriptor(&descriptor, {});
}

template <typename Find>
auto PluginRegistry::findLoading(Find find) const -> decltype(find()) {
  const std::lock_guard lock(loading_);
  do {
    if (auto found = find()) return found;
  } while (loadNextPending());
  return nullptr;
}

const std::vector<LoadedPlugin>& PluginRegistry::plugins() const {
  loadAllPending();
  return plugins_;
}
const std::vector<PluginFailure>& PluginRegistry::failures() const {
  loadAllPending();
  return failures_;
}
const std::vector<std::shared_ptr<const CaptureImporter>>& PluginRegistry::importers() const {
  loadAllPending();
  return importers_;
}
const std::vector<std::shared_ptr<const CaptureExporter>>& PluginRegistry::exporters() const {
  loadAllPending();
  return exporters_;
}
const std::vector<std::shared_ptr<const PoseMetric>>& PluginRegistry::metrics() const {
  loadAllPending();
  return metrics_;
}

Status PluginRegistry::registerDescriptor(const SeguePluginDescriptor* descriptor,
                                          const std::filesystem::path& library) const {
  const Location where{library.string()};
  if (descriptor == nullptr) {
    return fail(library,
                Status(StatusCode::Malformed, "entry point returned no descriptor", where));
  }
  if (descriptor->apiVersion != kPluginApiVersion) {
    return fail(library,
                Status(StatusCode::Unsupported,
                       "built for plugin API version " + std::to_string(descriptor->apiVersion) +
                           ", this program has " + std::to_string(kPluginApiVersion),
                       where));
  }
  if (descriptor->abiCheck != segueAbiCheck()) {
    return fail(library, Status(StatusCode::Unsupported,
                                "built against a different layout of core's types (rebuild the "
                                "plugin with this version of Segue)",
                                where));
  }
  if (descriptor->name == nullptr || descriptor->name[0] == '\0' ||
      descriptor->registerAll == nullptr) {
    return fail(library, Status(StatusCode::Malformed,
                                "descriptor lacks a name or a register function", where));
  }
  const std::string name = descriptor->name;
  for (const LoadedPlugin& plugin : plugins_) {
    if (plugin.name == name) {
      return fail(library, Status(StatusCode::InvalidArgument,
                                  "plugin '" + name + "' is already loaded from " +
                                      (plugin.library.empty() ? std::string("the program")
                                                              : plugin.library.string()),
                                  where));
    }
  }

  StagingRegistrar staging;
  try {
    descriptor->registerAll(&staging);
  } catch (const std::exception& error) {
    return fail(library,
                Status(StatusCode::Malformed,
                       "plugin '" + name + "' threw while registering: " + error.what(), where));
  } catch (...) {
    return fail(library, Status(StatusCode::Malformed,
                                "plugin '" + name +
                                    "' threw a non-standard exception while "
                                    "registering",
                                where));
  }

  std::string taken;
  if (anyNameTaken(importers_, staging.importers, taken) ||
      anyNameTaken(exporters_, staging.exporters, taken) ||
      anyNameTaken(metrics_, staging.metrics, taken)) {
    return fail(library, Status(StatusCode::InvalidArgument,
                                "plugin '" + name + "' registers '" + taken +
                                    "', a name another plugin already has",
                                where));
  }

  LoadedPlugin loaded{name,
                      descriptor->version != nullptr ? descriptor->version : "",
                      descriptor->description != nullptr ? descriptor->description : "",
                      library,
                      {},
                      {},
                      {}};
  for (auto& importer : staging.importers) {
    loaded.importers.push_back(importer->name());
    importers_.push_back(std::move(importer));
  }
  for (auto& exporter : staging.exporters) {
    loaded.exporters.push_back(exporter->name());
    exporters_.push_back(std::move(exporter));
  }
  for (auto& metric : staging.metrics) {
    loaded.metrics.push_back(metric->name());
    metrics_.push_back(std::move(metric));
  }
  plugins_.push_back(std::move(loaded));
  return Status::ok();
}

const CaptureImporter* PluginRegistry::importer(std::string_view name) const {
  return findLoading([&] { return findByName(importers_, name); });
}
const CaptureExporter* PluginRegistry::exporter(std::string_view name) const {
  return findLoading([&] { return findByName(exporters_, name); });
}
const PoseMetric* PluginRegistry::metric(std::string_view name) const {
  return findLoading([&] { return findByName(metrics_, name); });
}

const CaptureImporter* PluginRegistry::importerFor(const std::filesystem::path& path) const {
  // Importers already asked are not asked again after each further library.
  std::size_t asked = 0;
  return findLoading([&]() -> const CaptureImporter* {
    for (; asked < importers_.size(); ++asked) {
      try {
        if (importers_[asked]->canOpen(path)) return importers_[asked].get();
      } catch (...) {
        // A sniffing importer that throws simply does not claim the path.
      }
    }
    return nullptr;
  });
}

const CaptureExporter* PluginRegistry::exporterFor(const std::filesystem::path& path) const {
  const std::string extension = lowerExtension(path);
  return findLoading([&]() -> const CaptureExporter* {
    for (const auto& candidate : exporters_) {
      const auto listed = candidate->extensions();
      if (std::find(listed.begin(), listed.end(), extension) != listed.end())
        return candidate.get();
    }
    return nullptr;
  });
}

Result<std::unique_ptr<LivePreview>> PluginRegistry::openPreview(
    const std::string& source, const PluginOptions& options) const {
  const CaptureImporter* chosen = importerFor(source);
  if (chosen == nullptr) {
    return Status(StatusCode::NotFound, "no importer reads this live source (see segue plugins)",
                  Location{source});
  }
  return chosen->openPreview(source, options);
}

Result<Capture> PluginRegistry::open(const std::filesystem::path& path,
                                     const PluginOptions& options,
                                     std::string_view importerName) const {
  const Location where{path.string()};
  const CaptureImporter* chosen = importerName.empty() ? importerFor(path) : importer(importerName);
  std::error_code error;
  // Live sources ("openni2://...") are not files; anything else must exist.
  if (chosen == nullptr && !std::filesystem::exists(path, error)) {
    return Status(StatusCode::NotFound, "no such file or folder", where);
  }
  if (chosen == nullptr) {
    if (!importerName.empty()) {
      return Status(StatusCode::NotFound,
                    "no importer named '" + std::string(importerName) + "' (see segue plugins)",
                    where);
    }
    return Status(StatusCode::Unsupported,
                  "no importer recognises this file (see segue plugins for the formats)", where);
  }
  // An option the importer does not take is a mistake (a typo, another format's option), not
  // something to ignore: the capture would open without what the user asked for.
  const std::vector<PluginOptionInfo> known = chosen->options();
  for (const auto& [key, value] : options.values()) {
    // An entry may name several options that go together ("fx, fy, cx, cy").
    const bool takes =
        std::any_of(known.begin(), known.end(), [&key](const PluginOptionInfo& info) {
          std::string_view names = info.name;
          while (!names.empty()) {
            const std::size_t comma = names.find(',');
            std::string_view name = names.substr(0, comma);
            while (!name.empty() && name.front() == ' ')
              name.remove_prefix(1);
            while (!name.empty() && name.back() == ' ')
              name.remove_suffix(1);
            if (name == key) return true;
            names = comma == std::string_view::npos ? std::string_view() : names.substr(comma + 1);
          }
          return false;
        });
    if (takes) continue;
    std::string offered;
    for (const PluginOptionInfo& info : known)
      offered += (offered.empty() ? "" : ", ") + info.name;
    return Status(StatusCode::InvalidArgument,
                  "importer " + chosen->name() + " takes no option '" + key + "' (" +
                      (offered.empty() ? std::string("it takes none") : "it takes: " + offered) +
                      ")",
                  where);
  }
  try {
    // Whatever an importer built must hold together (frame counts, a plausible rate): a
    // capture that does not is refused here, naming the file, before anything sizes from it.
    Result<Capture> opened = chosen->open(path, options);
    if (opened) SEGUE_RETURN_IF_ERROR(opened->validate().within(where));
    return opened;
  } catch (const std::exception& thrown) {
    return Status(StatusCode::Malformed, "importer " + chosen->name() + " failed: " + thrown.what(),
                  where);
  } catch (...) {
    return Status(StatusCode::Malformed, "importer " + chosen->name() + " failed", where);
  }
}

Status PluginRegistry::write(const Capture& capture, const SkeletonTrack* track,
                             const std::filesystem::path& path, const PluginOptions& options,
                             std::string_view exporterName) const {
  const Location where{path.string()};
  const CaptureExporter* chosen = exporterName.empty() ? exporterFor(path) : exporter(exporterName);
  if (chosen == nullptr) {
    return Status(StatusCode::Unsupported,
                  exporterName.empty() ? "no exporter writes " + lowerExtension(path) + " files"
                                       : "no exporter named '" + std::string(exporterName) + "'",
                  where);
  }
  try {
    return chosen->write(capture, track, path, options);
  } catch (const std::exception& thrown) {
    return Status(StatusCode::IoError, "exporter " + chosen->name() + " failed: " + thrown.what(),
                  where);
  } catch (...) {
    return Status(StatusCode::IoError, "exporter " + chosen->name() + " failed", where);
  }
}

}  // namespace segue
