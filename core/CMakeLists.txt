# Core: the data model and algorithms, one static library per area (core/src/<area>), each
# declaring the areas it depends on. No Qt, no VTK. Eigen is public; PCL, JSON, PNG and logging
# stay private so that users of core compile fast. segue_core links every area.

# segue_add_module(<area> SOURCES ... [DEPENDS <areas>] [PRIVATE_LIBS <targets>])
function(segue_add_module area)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_LIBS" ${ARGN})
  set(target segue_${area})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen PRIVATE ${ARG_PRIVATE_LIBS})
  foreach(dependency ${ARG_DEPENDS})
    target_link_libraries(${target} PUBLIC segue_${dependency})
  endforeach()
  segue_target_warnings(${target})
  segue_target_optimised(${target})
  # Installed as Segue::<area> (the SDK: docs/sdk.md).
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${area})
  install(TARGETS ${target} EXPORT SegueTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/segue
          COMPONENT sdk)
  set_property(GLOBAL APPEND PROPERTY SEGUE_CORE_MODULES ${target})
endfunction()

# Areas in dependency order.
foreach(area util skeleton capture session synth cloud analysis corpus fitting skinning animation plugin)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/CMakeLists.txt)
    add_subdirectory(src/${area})
  endif()
endforeach()

add_library(segue_core INTERFACE)
get_property(modules GLOBAL PROPERTY SEGUE_CORE_MODULES)
target_link_libraries(segue_core INTERFACE ${modules})

# What a plugin links: the core types its interfaces name (docs/plugins.md).
add_library(segue_plugin_api INTERFACE)
target_link_libraries(segue_plugin_api INTERFACE segue_capture)
set_target_properties(segue_core PROPERTIES EXPORT_NAME core)
set_target_properties(segue_plugin_api PROPERTIES EXPORT_NAME plugin_api)
install(TARGETS segue_core segue_plugin_api EXPORT SegueTargets COMPONENT sdk)
install(DIRECTORY include/segue DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sdk)
