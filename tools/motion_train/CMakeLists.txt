# The learned motion model's training data (always built) and its libtorch trainer (only where Debian's
# libtorch-dev is installed: tools/install-deps installs it). libtorch stays in trainer.cpp.
add_library(motion_samples STATIC samples.cpp)
target_include_directories(motion_samples PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion_samples PUBLIC estimator sim PRIVATE mrio_warnings)

if(MRIO_WITH_TORCH)
  find_package(Torch QUIET)
endif()
if(Torch_FOUND)
  message(STATUS "libtorch: found, building the motion-model trainer")
  add_library(motion_train STATIC trainer.cpp)
  target_link_libraries(motion_train PUBLIC motion_samples PRIVATE ${TORCH_LIBRARIES})
  target_include_directories(motion_train SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  set(MRIO_HAVE_TORCH ON CACHE INTERNAL "libtorch found")
else()
  message(STATUS "libtorch: not found, mrio train-motion is not built (install libtorch-dev)")
  set(MRIO_HAVE_TORCH OFF CACHE INTERNAL "libtorch found")
endif()
