# Core: the data model and algorithms, one static library per area (core/src/<area>), each
# declaring the areas it depends on. No Qt, no VTK. Eigen is public; PCL, JSON, PNG and logging
# stay private so that users of core compile fast. segue_core links every area.

# segue_add_module(<area> SOURCES ... [DEPENDS <areas>] [PRIVATE_LIBS <targets>])
function(segue_add_module area)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_LIBS" ${ARGN})
  set(target segue_${area})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/core/include)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen PRIVATE ${ARG_PRIVATE_LIBS})
  foreach(dependency ${ARG_DEPENDS})
    target_link_libraries(${target} PUBLIC segue_${dependency})
  endforeach()
  segue_target_warnings(${target})
  segue_target_optimised(${target})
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
