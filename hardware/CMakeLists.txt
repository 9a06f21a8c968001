# Real devices and recordings: TI data-port TLV stream (more to come: serial, CLI, IMU, emulator,
# ROS bags). Depends on the estimator's data model only.
add_library(hardware STATIC
  tlv.cpp
  serial_port.cpp
  awr_cli.cpp
  emulator.cpp
  xsens.cpp
  live.cpp
)
target_link_libraries(hardware PUBLIC estimator PRIVATE util mrio_warnings)
