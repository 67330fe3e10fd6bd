#pragma once
// The file-dialog filters for importing a capture: one per importer plugin that reads files
// ("MSRC-12 Kinect v1 skeleton (*.csv)"), led by one that accepts every such extension.
// Importers of folder formats only (extension "/") are opened with the folder dialog instead.

#include <QStringList>

namespace segue {
class PluginRegistry;
}

namespace segue::app {

QStringList captureFileFilters(const PluginRegistry& registry);

}  // namespace segue::app
