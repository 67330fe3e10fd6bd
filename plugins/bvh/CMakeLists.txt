# The exporter wraps the animation area's BVH writer.
segue_add_plugin(bvh SOURCES BvhReader.cpp ENTRY BvhPlugin.cpp)
target_link_libraries(segue_plugin_bvh PRIVATE segue_animation)
