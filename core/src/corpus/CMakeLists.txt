file(GLOB corpusSources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
segue_add_module(corpus SOURCES ${corpusSources} DEPENDS analysis PRIVATE_LIBS OpenMP::OpenMP_CXX
                  nlohmann_json::nlohmann_json)
