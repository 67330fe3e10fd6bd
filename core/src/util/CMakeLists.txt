target_sources(segue_core PRIVATE Status.cpp)
