#include "GltfExporter.h"

namespace segue::plugins {
namespace {

void registerGltf(PluginRegistrar* registrar) {
  registrar->addExporter(std::make_shared<GltfTrackExporter>());
}

}  // namespace
}  // namespace segue::plugins

SEGUE_PLUGIN("gltf", "1.0", "glTF 2.0 skeleton animations", &segue::plugins::registerGltf)
