cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's config pulls in VTK's, which fails without it (REFERENCE.md section 7).
project(milli_rio VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(MRIO_BUILD_TESTS "Build the test suite" ON)
option(MRIO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

# The project card's packages. Each target links only what it uses.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common registration filters)
find_package(embree 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
if(MRIO_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MRIO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Warnings for our own code only (third-party headers come in as SYSTEM through imported targets).
add_library(mrio_warnings INTERFACE)
target_compile_options(mrio_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)

add_subdirectory(estimator)
add_subdirectory(sim)
add_subdirectory(hardware)
add_subdirectory(tools)

if(MRIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
