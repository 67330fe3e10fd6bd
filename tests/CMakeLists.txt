# segue_add_test(<name> SOURCES ... [LIBS ...] [LABELS ...] [ENVIRONMENT VAR=value ...])
# One executable per area or job; ctest sees every GoogleTest case with the given labels.
function(segue_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} segue_test_support GTest::gtest_main GTest::gmock)
  segue_target_warnings(${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # Caches the tests make stay in the build tree, not in the user's cache folder.
  list(APPEND ARG_ENVIRONMENT "SEGUE_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache")
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT "${ARG_ENVIRONMENT}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_library(segue_test_support INTERFACE)
target_include_directories(segue_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(segue_test_support INTERFACE
  SEGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SEGUE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SEGUE_SHARED_DATA_DIR="${SEGUE_SHARED_DATA_DIR}"
  SEGUE_SAMPLE_SESSIONS_DIR="${PROJECT_SOURCE_DIR}/sample_sessions"
  SEGUE_BINARY_DIR="${PROJECT_BINARY_DIR}")

foreach(area util skeleton capture session synth cloud analysis corpus fitting skinning animation plugin)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core/${area}/CMakeLists.txt)
    add_subdirectory(core/${area})
  endif()
endforeach()
if(NOT SEGUE_CORE_ONLY)
  foreach(part cli render app plugins samples install)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
      add_subdirectory(${part})
    endif()
  endforeach()
endif()
