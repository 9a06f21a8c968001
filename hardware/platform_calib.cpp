// The reve-style platform calibration file (radar pose in the IMU body frame, topics, radar rate).
#include <cmath>

#include "estimator/detail/yaml_reader.hpp"
#include "estimator/error.hpp"
#include "hardware/rosbag_import.hpp"

namespace mrio::hw {

Eigen::Matrix3d R_rio_radar() {
  Eigen::Matrix3d R;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return R;
}

PlatformCalibration read_platform_calibration(const std::string& path) {
  detail::YamlReader y(path);
  const YAML::Node& root = y.root();
  PlatformCalibration c;
  if (!root.IsMap()) {
    y.error(root, "", "expected a map of calibration keys");
    y.finish();
  }
  // Only the keys we use are required; others (radar_frame_ms, trigger topic, ...) are allowed.
  const double tx = y.get_double(root, "l_b_r_x", "", 0.0, true);
  const double ty = y.get_double(root, "l_b_r_y", "", 0.0, true);
  const double tz = y.get_double(root, "l_b_r_z", "", 0.0, true);
  const double qx = y.get_double(root, "q_b_r_x", "", 0.0, true);
  const double qy = y.get_double(root, "q_b_r_y", "", 0.0, true);
  const double qz = y.get_double(root, "q_b_r_z", "", 0.0, true);
  const double qw = y.get_double(root, "q_b_r_w", "", 1.0, true);
  c.radar_rate_hz = y.get_double(root, "radar_rate", "", 0.0);
  c.imu_topic = y.get_string(root, "topic_imu", "", "");
  c.radar_topic = y.get_string(root, "topic_radar_scan", "", "");
  const double qn = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (y.ok() && std::abs(qn - 1.0) > 1e-3) {
    y.error(root["q_b_r_w"], "q_b_r", "quaternion norm is " + std::to_string(qn) + ", expected 1 (x, y, z, w order)");
  }
  if (y.ok() && c.radar_rate_hz < 0.0) y.error(root["radar_rate"], "radar_rate", "must be positive [Hz]");
  y.finish();
  // q_b_r rotates reve's radar axes (x right, y boresight, z up) into the body; our radar frame (x
  // boresight, y left, z up) enters them as x_rio = -y, y_rio = x, z_rio = z.
  c.T_body_radar.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix() * R_rio_radar();
  c.T_body_radar.translation() = Eigen::Vector3d(tx, ty, tz);
  return c;
}

}  // namespace mrio::hw
