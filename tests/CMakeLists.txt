include(GoogleTest)

# One executable per module keeps rebuilds small; every test carries a CTest label.
#   mrio_test(NAME [LABEL label] [COST seconds] [LIBS lib...])
# COST is what ctest orders a first run by (longest first; later runs use the times it measured): give it to
# executables whose tests take seconds, so that a fresh clone does not start them last.
function(mrio_test name)
  cmake_parse_arguments(T "" "LABEL;COST" "LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${name}.cpp)
    add_executable(${name} unit/${name}.cpp)
  else()
    add_executable(${name} scenario/${name}.cpp)
  endif()
  target_link_libraries(${name} PRIVATE estimator ${T_LIBS} GTest::gtest_main mrio_warnings)
  target_compile_definitions(${name} PRIVATE MRIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MRIO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} COST ${T_COST} DISCOVERY_TIMEOUT 30)
endfunction()

# The shipped scenarios' simulations, kept in the build folder for the tests that share them
# (tests/support/scenario_cache.hpp); keyed by the simulator libraries' build.
add_library(mrio_test_cache STATIC support/scenario_cache.cpp)
target_include_directories(mrio_test_cache PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mrio_test_cache PUBLIC sim estimator PRIVATE sweep mrio_warnings)
target_compile_definitions(mrio_test_cache PRIVATE MRIO_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                                   MRIO_SIM_LIBRARY="$<TARGET_FILE:sim>"
                                                   MRIO_ESTIMATOR_LIBRARY="$<TARGET_FILE:estimator>")

mrio_test(test_time)
mrio_test(test_geometry)
mrio_test(test_trajectory)
mrio_test(test_dataset)
mrio_test(test_evaluation)
mrio_test(test_radar_config)
mrio_test(test_association)
mrio_test(test_motion LIBS sim)
mrio_test(test_imu_sim LIBS sim)
mrio_test(test_scene LIBS sim)
mrio_test(test_radar_sim LIBS sim mrio_test_cache LABEL sim)
mrio_test(test_scenario_cache LIBS sim mrio_test_cache LABEL sim)
mrio_test(test_cfar_noise LIBS sim)
mrio_test(test_fast_math LIBS sim)
mrio_test(test_walkers LIBS sim LABEL sim)
mrio_test(test_phase_calibration LIBS sim LABEL sim)
mrio_test(test_antenna_array LIBS sim LABEL sim)
mrio_test(test_ukf)
mrio_test(test_updaters)
mrio_test(test_motion_check)
mrio_test(test_pipeline LIBS sim)
mrio_test(test_scan_matcher)
mrio_test(test_tlv LIBS hardware)
mrio_test(test_awr_cli LIBS hardware)
mrio_test(test_xsens LIBS hardware)
mrio_test(test_live LIBS hardware sim mrio_test_cache COST 4)
mrio_test(test_rosbag LIBS hardware)
mrio_test(test_ros_odometry LIBS hardware sim mrio_test_cache)
mrio_test(test_sweep LIBS sweep)
# The Slurm scripts run one task for real: the test needs the mrio executable built.
mrio_test(test_sweep_slurm LIBS sweep)
mrio_test(test_dataset_cache LIBS sweep sim)
mrio_test(test_cloud_stats)
target_compile_definitions(test_sweep_slurm PRIVATE MRIO_EXECUTABLE="$<TARGET_FILE:mrio>")
add_dependencies(test_sweep_slurm mrio)
mrio_test(test_plot LIBS plot sim opencv_core opencv_imgcodecs)
mrio_test(test_calibrate LIBS calibrate)
mrio_test(test_lstm_motion)
# The map files against PCL's own readers (only this test includes PCL's io headers).
mrio_test(test_point_cloud_io LIBS pcl_io pcl_io_ply pcl_common)
target_include_directories(test_point_cloud_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(test_point_cloud_io PRIVATE ${PCL_DEFINITIONS})
if(MRIO_HAVE_TORCH)
  mrio_test(test_lstm_torch LIBS motion_train)
endif()
# The scenario regression suite runs in Release only (accuracy numbers of a Debug build mean nothing,
# and its speed would not fit the budget).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  mrio_test(test_regression LIBS sim mrio_test_cache LABEL scenario COST 2)
  mrio_test(test_calibration_scenarios LIBS sim calibrate LABEL scenario COST 2)
endif()

# Every parser as a fuzz target, replayed over its corpus and past crash inputs (tests/fuzz/README.md).
add_subdirectory(fuzz)

# The command line as a user runs it (exit codes, messages, JSON), and a cross-check of `mrio eval --json`
# against an independent numpy/scipy implementation of evo's APE. Both need Debian's python3 (tools/install-deps).
find_program(DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME cli.eval COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli_eval_test.py $<TARGET_FILE:mrio>
                               ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
add_test(NAME cli.evo_reference COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/evo_reference.py
                                        $<TARGET_FILE:mrio> ${CMAKE_CURRENT_BINARY_DIR}/evo_work)
set_tests_properties(cli.eval cli.evo_reference PROPERTIES LABELS "unit;cli")
# Sweeps: resume after a kill, shards merged equal the unsharded sweep.
add_test(NAME cli.sweep COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep_test.py $<TARGET_FILE:mrio>
                                ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_work)
set_tests_properties(cli.sweep PROPERTIES LABELS "unit;cli")
# The same on a real single-node Slurm started by the test (munged, slurmctld, slurmd on localhost, as root):
# the job array merged equals the unsharded sweep, a cancelled task resumes alone. Skipped without Slurm.
add_test(NAME cli.slurm COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.py $<TARGET_FILE:mrio>
                                ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_work)
set_tests_properties(cli.slurm PROPERTIES LABELS "cli;slurm" SKIP_RETURN_CODE 77 TIMEOUT 600)
# The recorder under kill -9: mrio live against the emulator, killed mid-run, repaired, read back.
add_test(NAME cli.live_kill COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli_live_kill_test.py $<TARGET_FILE:mrio>
                                    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/live_kill_work)
set_tests_properties(cli.live_kill PROPERTIES LABELS "unit;cli")
# The installed tree used from outside: cmake --install into a temporary prefix, moved, its mrio run, and
# an out-of-tree program built with find_package(mrio) (tests/consumer). Not under the sanitizers.
add_test(NAME cli.install COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli_install_test.py ${CMAKE_COMMAND}
                                  ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_work)
set_tests_properties(cli.install PROPERTIES LABELS "cli;install")
# The Python module (tools/python) with pytest, against the CLI it must agree with.
if(MRIO_HAVE_PYTHON)
  add_test(NAME python.pytest COMMAND ${DEBIAN_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS "cli;python"
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MRIO=$<TARGET_FILE:mrio>;MRIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
# The ROS bag import against an independent reader (python3-rosbag) on the real recording in ../shared.
if(MRIO_HAVE_ROSBAG)
  add_test(NAME cli.rosbag_reference COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli_rosbag_test.py
                                             $<TARGET_FILE:mrio> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/rosbag_work)
  set_tests_properties(cli.rosbag_reference PROPERTIES LABELS "unit;cli")
  # export-rosbag read back by python3-rosbag and by import-rosbag (both cloud layouts).
  add_test(NAME cli.rosbag_export COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli_rosbag_export_test.py
                                          $<TARGET_FILE:mrio> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/rosbag_export_work)
  set_tests_properties(cli.rosbag_export PROPERTIES LABELS "unit;cli")
endif()
# The ROS node on a ROS master on localhost, fed by rosbag play (the exported simulated bag and the real one).
if(MRIO_HAVE_ROS)
  # Two tests (the simulated bag with the bad parameters, the real bag), each on its own master: most of
  # their time is waiting for the bag to play, so they wait side by side.
  foreach(part sim real)
    add_test(NAME ros.node.${part} COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/ros_node_test.py
                                           $<TARGET_FILE:mrio> $<TARGET_FILE:mrio_ros> ${PROJECT_SOURCE_DIR}
                                           ${CMAKE_CURRENT_BINARY_DIR}/ros_node_work_${part} ${part})
    set_tests_properties(ros.node.${part} PROPERTIES LABELS "cli;ros" TIMEOUT 600)
  endforeach()
endif()

# Benchmarks (Google Benchmark): speed is measured here, never asserted in tests.
if(MRIO_BUILD_BENCHMARKS)
  add_executable(bench_sim bench/bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE sim benchmark::benchmark mrio_warnings)
  target_compile_definitions(bench_sim PRIVATE MRIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(MRIO_BUILD_BENCHMARKS)
  add_executable(bench_pipeline bench/bench_pipeline.cpp)
  target_link_libraries(bench_pipeline PRIVATE sim estimator benchmark::benchmark mrio_warnings)
  target_compile_definitions(bench_pipeline PRIVATE MRIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(MRIO_BUILD_BENCHMARKS)
  add_executable(bench_tlv bench/bench_tlv.cpp)
  target_link_libraries(bench_tlv PRIVATE hardware benchmark::benchmark mrio_warnings)
  target_compile_definitions(bench_tlv PRIVATE MRIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# A first run's order (seconds each took on 2 cores, 2026-12-22): the tests that mostly wait (for a bag to
# play, a Slurm array, a paced emulator) start first, beside the ones that compute.
foreach(cost_of ros.node.real=27 ros.node.sim=17 cli.slurm=16 cli.install=8 cli.sweep=4 cli.evo_reference=3
        cli.live_kill=3 cli.eval=3 cli.rosbag_reference=3 python.pytest=3 cli.rosbag_export=2)
  string(REPLACE "=" ";" pair ${cost_of})
  list(GET pair 0 test_name)
  list(GET pair 1 test_cost)
  if(TEST ${test_name})
    set_tests_properties(${test_name} PROPERTIES COST ${test_cost})
  endif()
endforeach()
