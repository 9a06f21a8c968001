# PNG charts and the figures of runs and sweeps (OpenCV only in chart.cpp).
add_library(plot STATIC chart.cpp figures.cpp)
target_include_directories(plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plot PUBLIC estimator sweep PRIVATE opencv_core opencv_imgproc opencv_imgcodecs mrio_warnings)
