# Parameter sweeps (mrio sweep, sweep-merge, sweep-status; Slurm job arrays): simulation + pipeline per cell.
add_library(sweep STATIC sweep.cpp slurm.cpp dataset_cache.cpp)
target_include_directories(sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sweep PUBLIC estimator PRIVATE sim yaml-cpp progress mrio_warnings ${CMAKE_DL_LIBS})
