# The person's clouds bound to their skeletons and played along motion-graph walks
# (docs/cloud-animation.md).
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree filters)
segue_add_module(skinning
  SOURCES CloudBinding.cpp WalkClouds.cpp WalkCloudMetrics.cpp
  DEPENDS analysis cloud synth
  PRIVATE_LIBS pcl_common pcl_kdtree pcl_filters OpenMP::OpenMP_CXX)
