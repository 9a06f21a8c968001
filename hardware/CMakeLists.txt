# Real devices and recordings: serial ports, the AWR1843 CLI and TLV data port, the Xsens IMU, the device
# emulator, live capture, and ROS bag import. Depends on the estimator's data model only.
add_library(hardware STATIC
  tlv.cpp
  serial_port.cpp
  awr_cli.cpp
  emulator.cpp
  xsens.cpp
  live.cpp
  platform_calib.cpp
  rosbag_import.cpp
  rosbag_export.cpp
  ros_odometry.cpp
)
target_link_libraries(hardware PUBLIC estimator PRIVATE util yaml-cpp $<BUILD_INTERFACE:mrio_warnings>)

# ROS1 bags through Debian's rosbag_storage (REFERENCE.md section 7). Its CMake config wants Debian's python.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(rosbag_storage QUIET)
find_package(sensor_msgs QUIET)
if(rosbag_storage_FOUND AND sensor_msgs_FOUND)
  message(STATUS "ROS bag import: enabled")
  target_sources(hardware PRIVATE rosbag_reader.cpp)
  # Debian's ROS message headers use std::allocator<void>::rebind, gone in C++20: this one file is C++17.
  set_source_files_properties(rosbag_reader.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
  target_include_directories(hardware SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
  target_link_libraries(hardware PRIVATE ${rosbag_storage_LIBRARIES} ${sensor_msgs_LIBRARIES})
  set(MRIO_HAVE_ROSBAG ON CACHE INTERNAL "ROS bag support")
else()
  message(STATUS "ROS bag import: disabled (install librosbag-storage-dev libsensor-msgs-dev)")
  target_sources(hardware PRIVATE rosbag_unavailable.cpp)
  set(MRIO_HAVE_ROSBAG OFF CACHE INTERNAL "ROS bag support")
endif()
