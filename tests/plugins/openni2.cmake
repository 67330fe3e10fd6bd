# Runs OpenNI2's Dummy device: the test program ends with _exit (no OpenNI::shutdown, which can
# hang on that driver) and has a watchdog, so a stuck driver fails the test instead of CI.
# A program the watchdog ended runs once more (tests/support/retry-on-watchdog.sh).
find_package(JPEG REQUIRED)  # the colour decoding test encodes its own JPEG
set(CMAKE_CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/tests/support/retry-on-watchdog.sh)
segue_add_test(openni2_test SOURCES OpenNi2Test.cpp LIBS segue_openni2_formats JPEG::JPEG
               LABELS io)
# The virtual camera driver, found by OpenNI2 in the build tree's openni2/ folder.
segue_add_test(virtual_camera_test SOURCES VirtualCameraTest.cpp
               LIBS segue_openni2_formats segue_plugin
               LABELS io ENVIRONMENT "LD_LIBRARY_PATH=${SEGUE_OPENNI2_ROOT}")
unset(CMAKE_CROSSCOMPILING_EMULATOR)
target_compile_definitions(virtual_camera_test PRIVATE
  SEGUE_BUILD_PLUGIN_FOLDER="${PROJECT_BINARY_DIR}/plugins")
add_dependencies(virtual_camera_test segue_virtual_camera segue_all_plugins)
