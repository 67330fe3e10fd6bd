segue_add_plugin(kinect_skeletons
  SOURCES UtKinectReader.cpp MsrAction3dReader.cpp NtuSkeletonReader.cpp ColumnCsvReader.cpp
  ENTRY KinectSkeletonsPlugin.cpp)
