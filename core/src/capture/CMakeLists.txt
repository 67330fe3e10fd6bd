segue_add_module(capture
  SOURCES Capture.cpp DepthFrame.cpp SkeletonTrack.cpp
          PngImages.cpp FrameFilePattern.cpp JointSetJson.cpp JsonFields.cpp
          NativeCaptureReader.cpp NativeCaptureWriter.cpp PngColourSource.cpp PngDepthSource.cpp
          TrackCsv.cpp TrackArchive.cpp FrameRange.cpp
          Msrc12Reader.cpp
  DEPENDS skeleton util
  PRIVATE_LIBS PNG::PNG nlohmann_json::nlohmann_json)
