# OpenNI2 from Debian's libopenni2-dev (headers in /usr/include/openni2).
find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2)
find_library(OPENNI2_LIBRARY OpenNI2)
if(NOT OPENNI2_INCLUDE_DIR OR NOT OPENNI2_LIBRARY)
  message(STATUS "openni2 plugin skipped: OpenNI2 not found (libopenni2-dev)")
  return()
endif()
# libjpeg (libjpeg-dev) decodes the colour frames of recordings made with lossy compression.
find_package(JPEG REQUIRED)
segue_add_plugin(openni2 SOURCES OniRecording.cpp OniColourFrames.cpp OpenNi2Device.cpp
  ENTRY OpenNi2Plugin.cpp LIBS ${OPENNI2_LIBRARY} JPEG::JPEG)
target_include_directories(segue_openni2_formats SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIR})

# Segue's virtual camera: an OpenNI2 driver that plays a capture as a live device. OpenNI2
# loads drivers from OpenNI2/Drivers beside the libOpenNI2.so it was loaded as, so the build
# tree gets such a folder (openni2/): a link to the system library, links to the system
# drivers (the recorder needs OniFile) and this driver. LD_LIBRARY_PATH=<build>/openni2 makes a
# program see it.
set(SEGUE_OPENNI2_ROOT ${PROJECT_BINARY_DIR}/openni2 CACHE INTERNAL "")
set(driverFolder ${SEGUE_OPENNI2_ROOT}/OpenNI2/Drivers)
file(MAKE_DIRECTORY ${driverFolder})
get_filename_component(openni2Library ${OPENNI2_LIBRARY} REALPATH)
file(CREATE_LINK ${openni2Library} ${SEGUE_OPENNI2_ROOT}/libOpenNI2.so.0 SYMBOLIC)
get_filename_component(openni2LibraryFolder ${openni2Library} DIRECTORY)
# Debian's OpenNI2 loads the files named lib*.so.0 there.
file(GLOB systemDrivers ${openni2LibraryFolder}/OpenNI2/Drivers/lib*.so.0)
foreach(driver ${systemDrivers})
  get_filename_component(driverName ${driver} NAME)
  file(CREATE_LINK ${driver} ${driverFolder}/${driverName} SYMBOLIC)
endforeach()

add_library(segue_virtual_camera MODULE virtual_camera/VirtualCameraDriver.cpp)
target_link_libraries(segue_virtual_camera PRIVATE segue_capture)
target_include_directories(segue_virtual_camera SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIR})
set_target_properties(segue_virtual_camera PROPERTIES OUTPUT_NAME SegueVirtualCamera PREFIX "lib"
                      SUFFIX ".so.0"
                      LIBRARY_OUTPUT_DIRECTORY ${driverFolder}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(segue_virtual_camera PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
segue_target_warnings(segue_virtual_camera)
segue_target_optimised(segue_virtual_camera)
add_dependencies(segue_all_plugins segue_virtual_camera)
# Installed where the system's OpenNI2 loads drivers when the prefix is /usr (the Debian
# package): every OpenNI2 program then lists the virtual camera when SEGUE_VIRTUAL_CAMERA names a
# capture, and none otherwise.
file(RELATIVE_PATH openni2LibraryUnderUsr /usr ${openni2LibraryFolder})
install(TARGETS segue_virtual_camera
        LIBRARY DESTINATION ${openni2LibraryUnderUsr}/OpenNI2/Drivers COMPONENT runtime)
