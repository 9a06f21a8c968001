# Real devices and recordings (issue 6). Until its sources land this is an interface target so the
# dependency direction (hardware -> estimator, never the other way) is fixed from the start.
add_library(hardware INTERFACE)
target_link_libraries(hardware INTERFACE estimator)
