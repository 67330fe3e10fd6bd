segue_add_test(depth_images_test SOURCES DepthImagesTest.cpp
  LIBS segue_depth_images_formats LABELS io)
