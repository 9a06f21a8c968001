# Hand-eye calibration of the radar extrinsic (OpenCV calib3d only in calibrate.cpp).
add_library(calibrate STATIC calibrate.cpp)
target_include_directories(calibrate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calibrate PUBLIC estimator PRIVATE opencv_core opencv_calib3d mrio_warnings)
