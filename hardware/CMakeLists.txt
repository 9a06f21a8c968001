# Real devices and recordings: TI data-port TLV stream (more to come: serial, CLI, IMU, emulator,
# ROS bags). Depends on the estimator's data model only.
add_library(hardware STATIC
  tlv.cpp
)
target_link_libraries(hardware PUBLIC estimator PRIVATE mrio_warnings)
