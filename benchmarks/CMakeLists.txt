# segue_add_benchmark(<name> SOURCES ... LIBS ...): Google Benchmark programs, never run by ctest.
function(segue_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE SEGUE_SAMPLE_SESSIONS_DIR="${PROJECT_SOURCE_DIR}/sample_sessions"
                                             SEGUE_SHARED_DATA_DIR="${SEGUE_SHARED_DATA_DIR}")
  segue_target_warnings(${name})
endfunction()

file(GLOB SEGUE_BENCHMARK_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${SEGUE_BENCHMARK_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
