file(GLOB analysisSources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
segue_add_module(analysis SOURCES ${analysisSources} DEPENDS capture PRIVATE_LIBS OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
# sqrt vectorises only when it need not set errno; results are unchanged (no fast-math).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/DistMotionTileKernel.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/FitAccuracy.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/ExemplarSearch.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/SubsequenceDtw.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
