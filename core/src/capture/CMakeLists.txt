target_sources(segue_core PRIVATE Capture.cpp DepthFrame.cpp SkeletonTrack.cpp)
