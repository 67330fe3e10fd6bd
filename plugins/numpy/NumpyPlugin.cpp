#include "NumpyExporter.h"

namespace segue::plugins {
namespace {

void registerNumpy(PluginRegistrar* registrar) {
  registrar->addExporter(std::make_shared<NumpyTrackExporter>());
}

}  // namespace
}  // namespace segue::plugins

SEGUE_PLUGIN("numpy", "1.0", "NumPy .npz archives of skeleton tracks",
             &segue::plugins::registerNumpy)
