segue_add_module(capture
  SOURCES Capture.cpp DepthFrame.cpp SkeletonTrack.cpp
  DEPENDS skeleton util)
