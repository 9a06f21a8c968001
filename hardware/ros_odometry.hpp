#pragma once
/// The estimator side of the ROS node (tools/ros/mrio_node.cpp is its ROS side): sensor_msgs/PointCloud2 and
/// sensor_msgs/Imu messages in, as rosbag_raw structs with their receive time in `bag_t`; poses and the map
/// out as plain numbers. Like rosbag_reader.hpp this header is C++17 and free of ROS and milli-rio types: the
/// node's translation unit includes ROS headers, which compile only as C++17.
///
/// Clocks follow mrio import-rosbag's rule, decided on the stream's first messages instead of the whole bag:
/// each topic's messages spanning its first `clock_window_s` choose its clock (header stamps, moved by the
/// median of receive time minus stamp, when every one of them has a stamp; the receive time otherwise). Until
/// both topics have chosen, messages wait; then the waiting ones go to the pipeline in time order (an IMU
/// sample before a scan at the same time, as mrio run feeds them), and later ones as they arrive. On a bag
/// whose stamps equal its receive times (mrio export-rosbag writes them so) the times are the importer's to
/// the nanosecond, and so are the poses.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hardware/rosbag_reader.hpp"

namespace mrio::hw {

struct RosOdometryOptions {
  std::string variant = "milli-rio";   ///< one of mrio run's variants
  std::string config_file;             ///< mrio run --config YAML (empty: none)
  std::string calibration_file;        ///< mrio calibrate's calibration.yaml (empty: none)
  std::string platform_calib_file;     ///< the rig, reve-style, as mrio import-rosbag --calib (empty: identity)
  std::string record_dir;              ///< records what the pipeline is fed as a dataset folder (empty: no)
  std::string radar_topic, imu_topic;  ///< names for messages and the recording; imu_topic empty: radar only
  double clock_window_s = 1.0;         ///< span of each topic's first messages that chooses its clock [s]
};

/// One pose, as the node publishes it.
struct RosPose {
  std::int64_t t_ns = 0;                ///< the scan's time on the IMU clock, as in mrio run's estimate.tum [ns]
  std::array<double, 3> p{};            ///< T_world_body: translation [m]
  std::array<double, 4> q{0, 0, 0, 1};  ///< T_world_body: rotation, x y z w
  /// Row-major 6x6 over (x, y, z, rotation about the world's x, y, z axes), nav_msgs/Odometry's order.
  std::array<double, 36> pose_covariance{};
  std::array<double, 3> v_body{};      ///< velocity in the body frame [m/s]
  std::array<double, 3> omega_body{};  ///< angular velocity in the body frame, gyro bias removed [rad/s]
  bool matched = false;                ///< the scan registered against the map
  /// A scan posed before, again: the filter went back and ran it once more (the motion check's rewind);
  /// the node publishes it on ~odometry_revised, not as the current pose.
  bool revised = false;
};

/// The radar and IMU topics a reve-style platform calibration names (empty where it names none); throws
/// std::runtime_error naming a bad file.
std::array<std::string, 2> calibration_topics(const std::string& platform_calib_file);

class RosOdometry {
 public:
  /// Resolves the configuration as mrio run does (defaults, the rig from the platform calibration, the
  /// calibration file, the config file, the variant); throws std::runtime_error naming a bad file or key.
  explicit RosOdometry(const RosOdometryOptions& options);
  ~RosOdometry();
  RosOdometry(const RosOdometry&) = delete;
  RosOdometry& operator=(const RosOdometry&) = delete;

  /// A radar message, `cloud.bag_t` its receive time [ns]; returns the poses that became ready.
  std::vector<RosPose> add_cloud(const rosbag_raw::Cloud& cloud);
  /// An IMU message, `imu.bag_t` its receive time [ns]; returns the poses that became ready.
  std::vector<RosPose> add_imu(const rosbag_raw::Imu& imu);
  /// The end of the stream: what still waits is processed.
  std::vector<RosPose> finish();

  /// The local map in the world frame: x, y, z of each point.
  std::vector<float> map_xyz() const;
  /// The problems since the last call (a malformed message, time going backwards), each naming its message.
  std::vector<std::string> take_problems();
  /// The resolved pipeline configuration as YAML (what mrio run --config reads).
  std::string config_yaml() const;
  /// One line: messages in, scans and samples fed, poses out, messages dropped, the clocks chosen.
  std::string summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mrio::hw
