# Tests of the plugins under plugins/: readers called directly (real captures from
# ../shared/data, skipping when absent; small fixtures from tests/data), and the plugin set as
# the program loads it.
segue_add_test(kinect_skeletons_test SOURCES KinectSkeletonsTest.cpp MsrAction3dTest.cpp
  LIBS segue_kinect_skeletons_formats LABELS io)

foreach(plugin depth_images point_clouds bvh openni2)
  if(TARGET segue_${plugin}_formats AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${plugin}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${plugin}.cmake)
  endif()
endforeach()

segue_add_test(installed_plugins_test SOURCES InstalledPluginsTest.cpp LIBS segue_plugin LABELS io)
target_compile_definitions(installed_plugins_test PRIVATE
  SEGUE_BUILD_PLUGIN_FOLDER="${PROJECT_BINARY_DIR}/plugins")
add_dependencies(installed_plugins_test segue_all_plugins)

segue_add_test(bad_input_test SOURCES BadInputTest.cpp LIBS segue_plugin LABELS io)
target_compile_definitions(bad_input_test PRIVATE
  SEGUE_BUILD_PLUGIN_FOLDER="${PROJECT_BINARY_DIR}/plugins")
add_dependencies(bad_input_test segue_all_plugins)
segue_add_test(c3d_test SOURCES C3dTest.cpp LIBS segue_c3d_formats LABELS io)
