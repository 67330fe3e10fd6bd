# segue_core: the data model and algorithms. No Qt, no VTK. Eigen is public; PCL, JSON, PNG and
# logging stay private so that users of core compile fast.
add_library(segue_core)
add_library(Segue::core ALIAS segue_core)
target_include_directories(segue_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(segue_core
  PUBLIC Eigen3::Eigen
  PRIVATE PNG::PNG nlohmann_json::nlohmann_json spdlog::spdlog OpenMP::OpenMP_CXX)
segue_target_warnings(segue_core)

# Each area lists its own sources.
foreach(area util skeleton capture session synth io cloud analysis animation plugin)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/CMakeLists.txt)
    add_subdirectory(src/${area})
  endif()
endforeach()
