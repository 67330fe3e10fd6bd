# C3D optical motion capture (header, parameters, integer or float points in Intel, DEC or MIPS
# format; analog samples skipped).
segue_add_plugin(c3d SOURCES C3dReader.cpp ENTRY C3dPlugin.cpp)
