segue_add_test(test_capture_model SOURCES SkeletonTrackTest.cpp DepthFrameTest.cpp CaptureTest.cpp
               FrameRangeTest.cpp
               LIBS segue_capture)
segue_add_test(test_native_format
               SOURCES DepthPngTest.cpp NativeFormatRoundTripTest.cpp NativeCaptureWriterTest.cpp
                       NativeFormatBadInputTest.cpp ColourStreamTest.cpp
               LIBS segue_capture nlohmann_json::nlohmann_json LABELS io)
