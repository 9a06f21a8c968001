# The status line of long commands (mrio simulate, run, sweep).
add_library(progress STATIC progress.cpp)
target_include_directories(progress PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(progress PRIVATE mrio_warnings)
