# The plugin host: registry, loader, and openCapture's hook into the importers.

segue_add_module(plugin
  SOURCES PluginRegistry.cpp PluginLoader.cpp FrameExport.cpp
  DEPENDS capture session
  PRIVATE_LIBS ${CMAKE_DL_LIBS})
# The build tree's plugin folder, so that programs run from the build tree find the plugins.
target_compile_definitions(segue_plugin PRIVATE SEGUE_BUILD_PLUGIN_DIR="${PROJECT_BINARY_DIR}/plugins"
                                                SEGUE_BUILD_TREE_DIR="${PROJECT_BINARY_DIR}")
