cmake_minimum_required(VERSION 3.22)
# C is needed: Debian's VTK config looks for MPI::MPI_C before anything else.
project(Segue VERSION 0.1.0 DESCRIPTION "Depth-camera human-motion research workbench"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SEGUE_CORE_ONLY "Build core and its tests only (no render, CLI, GUI, plugins)" OFF)
option(SEGUE_BUILD_TESTS "Build the test suite" ON)
option(SEGUE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SEGUE_STRICT_WARNINGS "Treat warnings as errors" OFF)
option(SEGUE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEGUE_WITH_MPI "segue corpus shares its blocks among MPI ranks under mpirun (OpenMPI)" OFF)
option(SEGUE_GENERATE_SAMPLES "Generate the sample sessions' frames as part of the build" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
# Before any install() rule: Debian's multiarch library folder under /usr.
include(GNUInstallDirs)
include(SegueWarnings)
include(SegueOptimisation)

set(SEGUE_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
    CACHE PATH "Folder with the public real captures used by tests (optional)")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
# Debian's libzip CMake package requires its command-line tools (libzip-tools); pkg-config
# needs only the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# glTF files through Debian's libtinygltf-dev (a shared library there).
find_package(TinyGLTF REQUIRED)
if(SEGUE_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

if(SEGUE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(SEGUE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(core)
if(NOT SEGUE_CORE_ONLY)
  find_package(CLI11 REQUIRED)
  add_subdirectory(workbench)
  add_subdirectory(plugins)
  add_subdirectory(sample_sessions)
endif()
if(NOT SEGUE_CORE_ONLY)
  include(SegueInstall)
endif()
if(SEGUE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SEGUE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
