# glTF 2.0 (.glb) skeleton animations; the writer is the animation area's (segue/animation/Gltf.h).
segue_add_plugin(gltf SOURCES GltfExporter.cpp ENTRY GltfPlugin.cpp)
target_link_libraries(segue_gltf_formats PUBLIC segue_animation)
