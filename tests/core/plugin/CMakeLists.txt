# Plugin libraries that exercise the loader: one good, and one for each way a library can fail.
set(fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/fixture_plugins)
foreach(fixture good_plugin no_entry_plugin wrong_version_plugin throwing_plugin)
  add_library(segue_test_${fixture} MODULE fixtures/${fixture}.cpp)
  target_link_libraries(segue_test_${fixture} PRIVATE segue_capture)
  set_target_properties(segue_test_${fixture} PROPERTIES PREFIX "" OUTPUT_NAME ${fixture}
                        LIBRARY_OUTPUT_DIRECTORY ${fixture_dir}
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(segue_test_${fixture} PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  target_link_options(segue_test_${fixture} PRIVATE -Wl,--exclude-libs,ALL)
  list(APPEND fixture_targets segue_test_${fixture})
endforeach()

segue_add_test(plugin_registry_test SOURCES PluginRegistryTest.cpp LIBS segue_plugin LABELS unit)
target_compile_definitions(plugin_registry_test PRIVATE SEGUE_FIXTURE_PLUGIN_DIR="${fixture_dir}")
add_dependencies(plugin_registry_test ${fixture_targets})
