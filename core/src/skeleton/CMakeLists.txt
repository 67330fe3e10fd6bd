segue_add_module(skeleton SOURCES JointSet.cpp Rig.cpp DEPENDS util)
