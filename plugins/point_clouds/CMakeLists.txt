# PCL io only (not ${PCL_LIBRARIES}, which drags in OpenNI 1 and VTK); PCL headers stay in the
# .cpp files.
find_package(PCL 1.10 QUIET COMPONENTS common io)
if(NOT PCL_FOUND)
  message(STATUS "point_clouds plugin skipped: PCL io not found")
  return()
endif()
segue_add_plugin(point_clouds SOURCES PointCloudSequence.cpp CloudHeaderCheck.cpp ENTRY PointCloudsPlugin.cpp
  LIBS pcl_io pcl_common)
target_include_directories(segue_point_clouds_formats SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(segue_point_clouds_formats PRIVATE ${PCL_DEFINITIONS})
