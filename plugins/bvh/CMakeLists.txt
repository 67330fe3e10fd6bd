# Reading is the animation area's BVH parser; the exporter wraps its writer.
segue_add_plugin(bvh SOURCES BvhReader.cpp ENTRY BvhPlugin.cpp)
target_link_libraries(segue_bvh_formats PUBLIC segue_animation)
