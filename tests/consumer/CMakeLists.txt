# A program outside the milli-rio tree, built against an installed milli-rio only (find_package), as a
# user's project would be. tests/cli_install_test.py installs the build into a temporary prefix and builds
# this against it.
cmake_minimum_required(VERSION 3.22)
project(mrio_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(mrio 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE mrio::estimator)
