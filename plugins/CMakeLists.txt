# Importers and exporters, each a shared library loaded at run time through core's plugin API
# (docs/plugins.md). Each plugin's format code is also a static library, so tests and fuzz
# targets call the readers directly.
#
# segue_add_plugin(<name> SOURCES <format code> ENTRY <plugin entry .cpp> [LIBS <targets>])
#   -> segue_<name>_formats (static) and segue_<name>.so in <build>/plugins.

add_custom_target(segue_all_plugins)

function(segue_add_plugin name)
  cmake_parse_arguments(ARG "" "ENTRY" "SOURCES;LIBS" ${ARGN})
  set(formats segue_${name}_formats)
  add_library(${formats} STATIC ${ARG_SOURCES})
  target_include_directories(${formats} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                               ${PROJECT_SOURCE_DIR}/plugins/common)
  target_link_libraries(${formats} PUBLIC segue_capture segue_plugin_common PRIVATE ${ARG_LIBS})
  set_target_properties(${formats} PROPERTIES CXX_VISIBILITY_PRESET hidden
                                              VISIBILITY_INLINES_HIDDEN ON)
  segue_target_warnings(${formats})
  segue_target_optimised(${formats})

  set(module segue_plugin_${name})
  add_library(${module} MODULE ${ARG_ENTRY})
  target_link_libraries(${module} PRIVATE ${formats})
  # Only the entry point is exported; the core code each plugin carries stays private to it.
  set_target_properties(${module} PROPERTIES PREFIX "" OUTPUT_NAME segue_${name}
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${module} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  segue_target_warnings(${module})
  segue_target_optimised(${module})
  install(TARGETS ${module} LIBRARY DESTINATION lib/segue/plugins COMPONENT runtime)
  add_dependencies(segue_all_plugins ${module})
endfunction()

add_library(segue_plugin_common STATIC common/TextScanner.cpp)
target_include_directories(segue_plugin_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(segue_plugin_common PUBLIC segue_capture)
set_target_properties(segue_plugin_common PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                     VISIBILITY_INLINES_HIDDEN ON)
segue_target_warnings(segue_plugin_common)
segue_target_optimised(segue_plugin_common)

foreach(plugin kinect_skeletons depth_images point_clouds bvh c3d gltf numpy openni2)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${plugin}/CMakeLists.txt)
    add_subdirectory(${plugin})
  endif()
endforeach()

option(SEGUE_FUZZ "Build libFuzzer targets of the plugin parsers (clang, ASan + UBSan)" OFF)
if(SEGUE_FUZZ)
  add_subdirectory(fuzz)
endif()

# Building the command line builds the plugins it lists.
if(TARGET segue)
  add_dependencies(segue segue_all_plugins)
endif()
