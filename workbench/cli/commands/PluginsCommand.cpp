// segue plugins: what loaded, from where, which formats each plugin reads and writes, and why
// any library found on the search path was not used.

#include <algorithm>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "segue/plugin/PluginRegistry.h"

namespace segue::cli {
namespace {

std::string joined(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& item : items)
    text += (text.empty() ? "" : " ") + item;
  return text;
}

void printOptions(const std::vector<PluginOptionInfo>& options) {
  for (const PluginOptionInfo& option : options) {
    std::cout << "        option " << option.name << ": " << option.description << "\n";
  }
}

int listPlugins(bool verbose, bool devices) {
  const PluginRegistry& registry = processPluginRegistry();
  std::cout << "Search path:\n";
  for (const auto& folder : defaultPluginSearchPath()) {
    const bool searched =
        std::find(registry.searchedFolders().begin(), registry.searchedFolders().end(), folder) !=
        registry.searchedFolders().end();
    std::cout << "  " << folder.string() << (searched ? "" : " (absent)") << "\n";
  }
  std::cout << "\nLoaded plugins: " << registry.plugins().size() << "\n";
  for (const LoadedPlugin& plugin : registry.plugins()) {
    std::cout << "  " << plugin.name << " " << plugin.version << " - " << plugin.description
              << "\n    from " << (plugin.library.empty() ? "the program" : plugin.library.string())
              << "\n";
    for (const std::string& name : plugin.importers) {
      const CaptureImporter* importer = registry.importer(name);
      std::cout << "    import " << name << " [" << joined(importer->extensions())
                << "]: " << importer->description() << "\n";
      if (verbose) printOptions(importer->options());
      if (devices) {
        for (const std::string& source : importer->liveSources()) {
          std::cout << "        device " << source << "\n";
        }
      }
    }
    for (const std::string& name : plugin.exporters) {
      const CaptureExporter* exporter = registry.exporter(name);
      std::cout << "    export " << name << " [" << joined(exporter->extensions())
                << "]: " << exporter->description() << "\n";
      if (verbose) printOptions(exporter->options());
    }
    for (const std::string& name : plugin.metrics) {
      std::cout << "    metric " << name << ": " << registry.metric(name)->description() << "\n";
    }
  }
  if (!registry.failures().empty()) {
    std::cout << "\nNot loaded: " << registry.failures().size() << "\n";
    for (const PluginFailure& failure : registry.failures()) {
      std::cout << "  " << failure.library.string() << ": " << failure.reason << "\n";
    }
  }
  return kExitOk;
}

Command makePluginsCommand(CLI::App& parent) {
  Command command;
  command.app = parent.add_subcommand(
      "plugins", "List the importer/exporter plugins that loaded, and why any did not");
  auto verbose = std::make_shared<bool>(false);
  auto devices = std::make_shared<bool>(false);
  command.app->add_flag("--options", *verbose, "Also list each format's options");
  command.app->add_flag("--devices", *devices, "Also list connected live devices (cameras)");
  command.run = [verbose, devices] { return listPlugins(*verbose, *devices); };
  return command;
}

}  // namespace

SEGUE_REGISTER_COMMAND(makePluginsCommand);

}  // namespace segue::cli
