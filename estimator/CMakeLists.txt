# The estimator core: data types, formats, evaluation (and later association, matching, filter).
# Links Eigen and yaml-cpp (privately); nothing of Embree, devices, OpenCV or ROS.
add_library(estimator STATIC
  error.cpp
  time.cpp
  geometry.cpp
  types.cpp
  text_io.cpp
  trajectory.cpp
  evaluation.cpp
  dataset.cpp
  radar_config.cpp
  hungarian.cpp
  association.cpp
  state.cpp
  ukf.cpp
  propagator.cpp
  health.cpp
  updaters/updater.cpp
  updaters/learned_velocity.cpp
  updaters/gravity.cpp
  updaters/baro.cpp
  updaters/floor.cpp
  updaters/standstill.cpp
  updaters/doppler_velocity.cpp
  updaters/registration.cpp
  config_schema.cpp
  motion_model.cpp
  lstm_motion.cpp
  scan_matcher.cpp
  motion_check.cpp
  pipeline.cpp
  runner.cpp
  doppler.cpp
  cloud_stats.cpp
  point_cloud_io.cpp
  data_files.cpp
  evo_archive.cpp
  detail/yaml_reader.cpp
)
# Headers are included as "estimator/x.hpp": from the source tree here, from PREFIX/include/mrio installed.
target_include_directories(estimator PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/mrio>)
target_link_libraries(estimator PUBLIC Eigen3::Eigen PRIVATE yaml-cpp ${PCL_LIBRARIES} $<BUILD_INTERFACE:mrio_warnings>)
target_include_directories(estimator SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(estimator PRIVATE ${PCL_DEFINITIONS})
# PCL's registration templates, instantiated in scan_matcher.cpp (see there why), trip GCC 12's
# -Warray-bounds and -Wmaybe-uninitialized inside Eigen; the warnings are theirs, not ours.
set_source_files_properties(scan_matcher.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds;-Wno-maybe-uninitialized")
