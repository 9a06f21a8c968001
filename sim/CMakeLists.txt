# The simulator: scenes, motion, IMU and radar simulation, scenarios. Embree and tinyobjloader stay in
# their .cpp files; OpenCV only in the top-view drawing.
add_library(sim STATIC
  scene.cpp
  raycaster.cpp
  motion.cpp
  imu_sim.cpp
  radar_sim.cpp
  phase_calibration.cpp
  scenario.cpp
  topview.cpp
)
target_link_libraries(sim PUBLIC estimator
                          PRIVATE embree tinyobjloader::tinyobjloader yaml-cpp opencv_core opencv_imgproc
                                  opencv_imgcodecs $<BUILD_INTERFACE:mrio_warnings>)
