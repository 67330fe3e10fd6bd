segue_add_plugin(depth_images SOURCES DepthImageFolder.cpp ENTRY DepthImagesPlugin.cpp)
