# libFuzzer targets, one per parser, under AddressSanitizer + UndefinedBehaviorSanitizer.
# Configure a separate build with clang:
#   CC=clang CXX=clang++ cmake --preset dev -B build/fuzz -DSEGUE_FUZZ=ON -DSEGUE_STRICT_WARNINGS=OFF
#   cmake --build build/fuzz --target segue_fuzzers && ctest --test-dir build/fuzz -L fuzz
# Each parser's sources are compiled into its fuzzer (instrumented); core's libraries are linked
# as they are. The `fuzz` ctest label runs every fuzzer for a few seconds from its corpus of
# malformed files (tests/data/bad/<importer>).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEGUE_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

set(SEGUE_FUZZ_SECONDS 5 CACHE STRING "Seconds each fuzzer runs in the fuzz ctest label")
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
add_custom_target(segue_fuzzers)

# segue_add_fuzzer(<name> CORPUS <tests/data/bad subfolder> SOURCES ... [LIBS ...])
function(segue_add_fuzzer name)
  cmake_parse_arguments(ARG "" "CORPUS" "SOURCES;LIBS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${name}Fuzzer.cpp ${ARG_SOURCES}
                 ${PROJECT_SOURCE_DIR}/plugins/common/TextScanner.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/common
                                               ${PROJECT_SOURCE_DIR}/core/include)
  target_compile_options(${target} PRIVATE ${fuzz_flags})
  target_link_options(${target} PRIVATE ${fuzz_flags})
  target_link_libraries(${target} PRIVATE segue_capture ${ARG_LIBS})
  add_dependencies(segue_fuzzers ${target})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${corpus})
  # New inputs go to the build tree's corpus; the committed bad files seed it.
  add_test(NAME fuzz.${name}
           COMMAND ${target} -max_total_time=${SEGUE_FUZZ_SECONDS} -rss_limit_mb=2048
                   -timeout=10 ${corpus} ${PROJECT_SOURCE_DIR}/tests/data/bad/${ARG_CORPUS})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz)
endfunction()

set(plugins ${PROJECT_SOURCE_DIR}/plugins)
segue_add_fuzzer(Bvh CORPUS bvh
                 SOURCES ${plugins}/bvh/BvhReader.cpp
                         ${PROJECT_SOURCE_DIR}/core/src/animation/BvhReader.cpp
                 LIBS segue_animation)
segue_add_fuzzer(C3d CORPUS c3d SOURCES ${plugins}/c3d/C3dReader.cpp)
segue_add_fuzzer(UtKinect CORPUS utkinect SOURCES ${plugins}/kinect_skeletons/UtKinectReader.cpp)
segue_add_fuzzer(MsrAction3d CORPUS msr_action3d
                 SOURCES ${plugins}/kinect_skeletons/MsrAction3dReader.cpp)
segue_add_fuzzer(NtuSkeleton CORPUS ntu_skeleton
                 SOURCES ${plugins}/kinect_skeletons/NtuSkeletonReader.cpp)
segue_add_fuzzer(ColumnCsv CORPUS kinect_csv
                 SOURCES ${plugins}/kinect_skeletons/ColumnCsvReader.cpp)
find_package(JPEG REQUIRED)
segue_add_fuzzer(Oni CORPUS oni
                 SOURCES ${plugins}/openni2/OniRecording.cpp ${plugins}/openni2/OniColourFrames.cpp
                 LIBS JPEG::JPEG)
segue_add_fuzzer(DepthFolder CORPUS raw_depth SOURCES ${plugins}/depth_images/DepthImageFolder.cpp)
find_package(PCL 1.10 QUIET COMPONENTS common io)
if(PCL_FOUND)
  segue_add_fuzzer(PointCloud CORPUS point_cloud
                   SOURCES ${plugins}/point_clouds/PointCloudSequence.cpp
                           ${plugins}/point_clouds/CloudHeaderCheck.cpp
                   LIBS pcl_io pcl_common)
  target_include_directories(fuzz_PointCloud SYSTEM PRIVATE ${PCL_INCLUDE_DIRS}
                                                            ${plugins}/point_clouds)
endif()
target_include_directories(fuzz_Bvh PRIVATE ${plugins}/bvh)
target_include_directories(fuzz_C3d PRIVATE ${plugins}/c3d)
target_include_directories(fuzz_UtKinect PRIVATE ${plugins}/kinect_skeletons)
target_include_directories(fuzz_MsrAction3d PRIVATE ${plugins}/kinect_skeletons)
target_include_directories(fuzz_NtuSkeleton PRIVATE ${plugins}/kinect_skeletons)
target_include_directories(fuzz_ColumnCsv PRIVATE ${plugins}/kinect_skeletons)
target_include_directories(fuzz_Oni PRIVATE ${plugins}/openni2)
target_include_directories(fuzz_DepthFolder PRIVATE ${plugins}/depth_images)
