#include "session/CaptureFileFilters.h"

#include <QObject>

#include "segue/plugin/PluginRegistry.h"

namespace segue::app {

QStringList captureFileFilters(const PluginRegistry& registry) {
  QStringList filters;
  QStringList every;
  for (const auto& importer : registry.importers()) {
    QStringList patterns;
    for (const std::string& extension : importer->extensions()) {
      if (extension == "/" || extension.empty()) continue;
      const QString pattern = QStringLiteral("*") + QString::fromStdString(extension);
      patterns << pattern;
      if (!every.contains(pattern)) every << pattern;
    }
    if (patterns.isEmpty()) continue;
    filters << QStringLiteral("%1 (%2)").arg(QString::fromStdString(importer->description()),
                                             patterns.join(QLatin1Char(' ')));
  }
  if (!every.isEmpty()) {
    filters.prepend(QObject::tr("Every capture format (%1)").arg(every.join(QLatin1Char(' '))));
  }
  filters << QObject::tr("All files (*)");
  return filters;
}

}  // namespace segue::app
