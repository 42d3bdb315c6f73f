cmake_minimum_required(VERSION 3.22)
project(handloop VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the renderer and tracker are only meaningful optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HANDLOOP_BUILD_TESTS "Build the GoogleTest tests" ON)
option(HANDLOOP_BUILD_BENCHMARKS "Build the Google Benchmark benchmarks" ON)
option(HANDLOOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HANDLOOP_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies HANDLOOP_SANITIZE)" OFF)

add_compile_options(-Wall -Wextra)
# One instrumented build serves the sanitizer tests and the fuzz targets: everything
# gets libFuzzer's coverage hooks (fuzzer-no-link), only fuzz/ links libFuzzer's main.
if(HANDLOOP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HANDLOOP_FUZZ=ON needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
      "configure with -DCMAKE_CXX_COMPILER=clang++ (Debian: clang, libclang-rt-14-dev)")
  endif()
  set(HANDLOOP_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(HANDLOOP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(embree 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp 5 REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(xxhash REQUIRED)  # cmake/Findxxhash.cmake: Debian ships no CMake package
# PCL (handloop dataset --pcd): its headers and two libraries, found directly. Debian's
# PCLConfig.cmake asks VTK for every component, and VTK::mpi then needs MPI's targets.
find_path(PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 REQUIRED)
find_library(PCL_COMMON_LIBRARY pcl_common REQUIRED)
find_library(PCL_IO_LIBRARY pcl_io REQUIRED)

include(GNUInstallDirs)

add_subdirectory(sim)
add_subdirectory(tracker)
add_subdirectory(tools)

if(HANDLOOP_FUZZ)
  add_subdirectory(fuzz)
endif()

if(HANDLOOP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

# Exported CMake package: find_package(handloop) then link handloop::sim.
include(CMakePackageConfigHelpers)
install(EXPORT handloopTargets NAMESPACE handloop:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handloop)
configure_package_config_file(cmake/handloopConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/handloopConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handloop)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/handloopConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/handloopConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/handloopConfigVersion.cmake cmake/Findxxhash.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handloop)
install(DIRECTORY meshes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/handloop/meshes)
