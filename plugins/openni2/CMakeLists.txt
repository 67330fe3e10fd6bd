# OpenNI2 from Debian's libopenni2-dev (headers in /usr/include/openni2).
find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2)
find_library(OPENNI2_LIBRARY OpenNI2)
if(NOT OPENNI2_INCLUDE_DIR OR NOT OPENNI2_LIBRARY)
  message(STATUS "openni2 plugin skipped: OpenNI2 not found (libopenni2-dev)")
  return()
endif()
segue_add_plugin(openni2 SOURCES OniRecording.cpp OpenNi2Device.cpp ENTRY OpenNi2Plugin.cpp
  LIBS ${OPENNI2_LIBRARY})
target_include_directories(segue_openni2_formats SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIR})
