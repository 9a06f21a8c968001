add_subdirectory(progress)
add_subdirectory(sweep)
add_subdirectory(plot)
add_subdirectory(calibrate)
add_subdirectory(motion_train)
add_executable(mrio
  mrio/main.cpp
  mrio/dispatch.cpp
  mrio/cmd_eval.cpp
  mrio/cmd_check.cpp
  mrio/cmd_simulate.cpp
  mrio/cmd_run.cpp
  mrio/cmd_import_tlv.cpp
  mrio/cmd_live.cpp
  mrio/cmd_import_rosbag.cpp
  mrio/cmd_export_rosbag.cpp
  mrio/cmd_sweep.cpp
  mrio/cmd_plot.cpp
  mrio/cmd_calibrate.cpp
  mrio/cmd_config.cpp
  mrio/cmd_stats.cpp
  mrio/report.cpp
)
target_link_libraries(mrio PRIVATE estimator sim hardware sweep plot calibrate progress CLI11::CLI11 nlohmann_json::nlohmann_json mrio_warnings)
# The commit mrio was built from, for report.md (cmake/build_info.cmake, refreshed at every build).
set(MRIO_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(mrio_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${MRIO_BUILD_INFO} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${MRIO_BUILD_INFO} COMMENT "" VERBATIM)
target_sources(mrio PRIVATE ${MRIO_BUILD_INFO})
add_dependencies(mrio mrio_build_info)
# `mrio train-motion` is this second executable (mrio execs it): libtorch takes about a second to load,
# which every other command, and every CLI test, would pay.
if(MRIO_HAVE_TORCH)
  add_executable(mrio-train-motion mrio/train_motion_main.cpp mrio/dispatch.cpp mrio/cmd_train_motion.cpp)
  target_link_libraries(mrio-train-motion PRIVATE estimator sim motion_train CLI11::CLI11 mrio_warnings)
  add_dependencies(mrio mrio-train-motion)
  install(TARGETS mrio-train-motion RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The Python module `mrio` (pybind11 from Debian; docs/python.md) into build/python. Not under the
# sanitizers: Debian's python3 does not load an ASan-built extension.
# pybind11 asks PYTHON_EXECUTABLE which Python to build for: Debian's, whatever libtorch's package left in
# the cache from PATH (a pyenv shim on this machine, REFERENCE.md section 7).
if(EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
endif()
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND NOT MRIO_SANITIZE)
  message(STATUS "Python module: enabled")
  # NO_EXTRAS: no LTO (a serial link step, and GCC 12 false alarms inside libstdc++ under it).
  pybind11_add_module(mrio_python NO_EXTRAS python/mrio_python.cpp)
  set_target_properties(mrio_python PROPERTIES OUTPUT_NAME mrio LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(mrio_python PRIVATE estimator sim mrio_warnings)
  install(TARGETS mrio_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
  set(MRIO_HAVE_PYTHON ON CACHE INTERNAL "Python module")
else()
  message(STATUS "Python module: disabled (install pybind11-dev)")
  set(MRIO_HAVE_PYTHON OFF CACHE INTERNAL "Python module")
endif()

# The ROS1 node `mrio_ros` (docs/ros.md), where Debian's roscpp and message packages are found. Its one
# source includes ROS headers, so it is C++17 (as hardware/rosbag_reader.cpp) and sees milli-rio only through
# the C++17 header hardware/ros_odometry.hpp.
find_package(roscpp QUIET)
find_package(nav_msgs QUIET)
find_package(tf2_msgs QUIET)
# Not under the sanitizers: its one file is ROS glue; the logic behind it (hardware/ros_odometry.cpp) is unit
# tested there.
if(roscpp_FOUND AND nav_msgs_FOUND AND tf2_msgs_FOUND AND MRIO_HAVE_ROSBAG AND NOT MRIO_SANITIZE)
  message(STATUS "ROS node: enabled")
  add_executable(mrio_ros ros/mrio_node.cpp)
  set_source_files_properties(ros/mrio_node.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
  target_include_directories(mrio_ros SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS} ${nav_msgs_INCLUDE_DIRS} ${tf2_msgs_INCLUDE_DIRS})
  target_link_libraries(mrio_ros PRIVATE hardware ${roscpp_LIBRARIES} ${nav_msgs_LIBRARIES} ${tf2_msgs_LIBRARIES} mrio_warnings)
  install(TARGETS mrio_ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(MRIO_HAVE_ROS ON CACHE INTERNAL "ROS node")
else()
  message(STATUS "ROS node: disabled (install libroscpp-dev libnav-msgs-dev libtf2-msgs-dev)")
  set(MRIO_HAVE_ROS OFF CACHE INTERNAL "ROS node")
endif()
