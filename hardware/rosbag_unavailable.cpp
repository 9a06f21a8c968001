// Built instead of rosbag_reader.cpp when Debian's ROS bag libraries are absent: the rest of the project
// builds, and `mrio import-rosbag` says what to install.
#include <stdexcept>

#include "hardware/rosbag_import.hpp"

namespace mrio::hw {

bool rosbag_support() {
  return false;
}

namespace rosbag_raw {

namespace {
[[noreturn]] void unavailable() {
  throw std::runtime_error(
      "this build has no ROS bag support (install librosbag-storage-dev and libsensor-msgs-dev, e.g. with "
      "tools/install-deps, and rebuild)");
}
}  // namespace

std::map<std::string, std::string> topics(const std::string&) {
  unavailable();
}

Contents read(const std::string&, const std::string&, const std::string&, const std::string&) {
  unavailable();
}

void write(const std::string&, const Output&) {
  unavailable();
}

}  // namespace rosbag_raw
}  // namespace mrio::hw
