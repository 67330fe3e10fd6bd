segue_add_module(skeleton SOURCES JointSet.cpp DEPENDS util)
