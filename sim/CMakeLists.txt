# The simulator: scenes, motion, IMU and radar simulation, scenarios. Embree and tinyobjloader stay in
# their .cpp files. It draws nothing: `mrio simulate`'s top view is tools/plot's.
add_library(sim STATIC
  scene.cpp
  raycaster.cpp
  motion.cpp
  imu_sim.cpp
  baro_sim.cpp
  antenna_array.cpp
  radar_sim.cpp
  cfar_noise.cpp
  walkers.cpp
  phase_calibration.cpp
  scenario.cpp
)
target_link_libraries(sim PUBLIC estimator
                          PRIVATE embree tinyobjloader::tinyobjloader yaml-cpp $<BUILD_INTERFACE:mrio_warnings>)
# The radar's inner loops call sqrt on values that cannot be negative: without errno they vectorise.
target_compile_options(sim PRIVATE -fno-math-errno)
