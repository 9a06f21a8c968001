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
  detail/yaml_reader.cpp
)
target_include_directories(estimator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(estimator PUBLIC Eigen3::Eigen PRIVATE yaml-cpp mrio_warnings)
