# Person segmentation with PCL. Only the components used are linked: ${PCL_LIBRARIES} would
# drag OpenNI 1 and VTK into every program that uses core.
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search sample_consensus filters
                                          segmentation)
segue_add_module(cloud
  SOURCES PersonSegmenter.cpp PointCloudFile.cpp PersonCloudSequence.cpp CaptureSegmentation.cpp
  DEPENDS capture
  PRIVATE_LIBS pcl_common pcl_io pcl_kdtree pcl_search pcl_sample_consensus pcl_filters
               pcl_segmentation OpenMP::OpenMP_CXX)
