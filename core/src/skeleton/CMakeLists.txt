target_sources(segue_core PRIVATE JointSet.cpp)
