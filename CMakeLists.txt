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

# Sanitizer and fuzzing builds (tools/run-sanitizers configures build-san with both, under clang).
option(MRIO_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MRIO_FUZZ "Also build the libFuzzer binaries of tests/fuzz (needs clang)" OFF)
option(MRIO_WITH_TORCH "Build the motion-model trainer where libtorch is installed" ON)
if(MRIO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops trusting malloc's 16-byte alignment and frees every block as hand-aligned,
  # while Debian's libpcl was built trusting it: clouds allocated inside libpcl would then be freed at
  # the wrong address. Trusting malloc is right on x86-64 glibc.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(MRIO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MRIO_FUZZ needs clang's libFuzzer (configure with CXX=clang++; tools/run-sanitizers does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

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
target_compile_options(mrio_warnings INTERFACE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)

include(GNUInstallDirs)  # install folders, used by the subdirectories' install() rules too
add_subdirectory(estimator)
add_subdirectory(sim)
add_subdirectory(hardware)
add_subdirectory(tools)

# The shipped data (models, radar .cfg files, scenes, scenarios) is found at run time in share/mrio beside
# the program's bin/ (estimator/data_files.hpp). The build tree mirrors that layout with links to the
# repository's folders, so build/bin/mrio finds build/share/mrio/models as an installed mrio finds
# PREFIX/share/mrio/models. The scenarios' relative paths (../scenes, ../hardware/configs) hold in both.
set(MRIO_BUILD_DATA_DIR ${CMAKE_BINARY_DIR}/share/mrio)
set(MRIO_DATA_FOLDERS models scenes scenarios hardware/configs)
file(MAKE_DIRECTORY ${MRIO_BUILD_DATA_DIR}/hardware)
foreach(folder ${MRIO_DATA_FOLDERS})
  if(NOT IS_SYMLINK ${MRIO_BUILD_DATA_DIR}/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${MRIO_BUILD_DATA_DIR}/${folder} SYMBOLIC)
  endif()
endforeach()

# Install: `cmake --install build --prefix P` puts the mrio CLI in P/bin, the libraries in P/lib, their
# headers in P/include/mrio/{estimator,sim,hardware}, the data in P/share/mrio, and a CMake package in
# P/lib/cmake/mrio: find_package(mrio) gives mrio::estimator, mrio::sim and mrio::hardware. Their
# private dependencies stay private (link-only, found again by the package for the static libraries).
include(CMakePackageConfigHelpers)
set(MRIO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/mrio)
foreach(lib estimator sim hardware)
  # Position-independent, so that they link into shared objects too (the Python module, a user's plugin).
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${lib} OUTPUT_NAME mrio_${lib} POSITION_INDEPENDENT_CODE ON)
  add_library(mrio::${lib} ALIAS ${lib})
  install(DIRECTORY ${lib}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mrio/${lib}
          FILES_MATCHING PATTERN "*.hpp" PATTERN detail EXCLUDE PATTERN configs EXCLUDE)
endforeach()
install(TARGETS estimator sim hardware EXPORT mrioTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mrio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT mrioTargets NAMESPACE mrio:: DESTINATION ${MRIO_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/mrioConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mrioConfig.cmake
                              INSTALL_DESTINATION ${MRIO_INSTALL_CMAKEDIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mrioConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mrioConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mrioConfigVersion.cmake
        DESTINATION ${MRIO_INSTALL_CMAKEDIR})
install(DIRECTORY models scenes scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/mrio)
install(FILES LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/mrio)
install(DIRECTORY hardware/configs DESTINATION ${CMAKE_INSTALL_DATADIR}/mrio/hardware)

if(MRIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
