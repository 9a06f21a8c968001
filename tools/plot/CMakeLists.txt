# Charts (cairo: PNG, SVG and PDF with real fonts; only in chart.cpp) and the figures of runs and sweeps.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-pdf)
add_library(plot STATIC chart.cpp figures.cpp)
target_include_directories(plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plot PUBLIC estimator sweep PRIVATE PkgConfig::CAIRO mrio_warnings)
