add_subdirectory(progress)
add_subdirectory(sweep)
add_subdirectory(plot)
add_subdirectory(calibrate)
add_subdirectory(motion_train)
add_executable(mrio
  mrio/main.cpp
  mrio/cmd_eval.cpp
  mrio/cmd_check.cpp
  mrio/cmd_simulate.cpp
  mrio/cmd_run.cpp
  mrio/cmd_import_tlv.cpp
  mrio/cmd_live.cpp
  mrio/cmd_import_rosbag.cpp
  mrio/cmd_sweep.cpp
  mrio/cmd_plot.cpp
  mrio/cmd_calibrate.cpp
  mrio/cmd_config.cpp
  mrio/report.cpp
)
target_link_libraries(mrio PRIVATE estimator sim hardware sweep plot calibrate progress CLI11::CLI11 nlohmann_json::nlohmann_json mrio_warnings)
if(MRIO_HAVE_TORCH)
  target_sources(mrio PRIVATE mrio/cmd_train_motion.cpp)
  target_link_libraries(mrio PRIVATE motion_train)
  target_compile_definitions(mrio PRIVATE MRIO_HAVE_TORCH)
endif()
