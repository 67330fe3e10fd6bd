segue_add_test(test_capture_model SOURCES SkeletonTrackTest.cpp DepthFrameTest.cpp CaptureTest.cpp
               LIBS segue_capture)
