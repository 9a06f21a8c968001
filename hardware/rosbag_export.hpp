#pragma once
/// A dataset as a ROS1 bag, for other radar-inertial estimators: radar scans as sensor_msgs/PointCloud2 in
/// the layout of ti_mmwave_rospkg or of the rio/reve family, IMU samples as sensor_msgs/Imu, barometer samples as
/// sensor_msgs/FluidPressure, and the ground
/// truth as geometry_msgs/PoseStamped and TwistStamped; plus a reve/ekf_rio-style calibration file.
/// No ROS type appears here (see rosbag_reader.hpp).

#include <optional>
#include <string>

#include "estimator/dataset.hpp"
#include "hardware/rosbag_reader.hpp"

namespace mrio::hw {

/// The PointCloud2 layouts written.
enum class BagCloudFormat {
  /// ti_mmwave_rospkg's: float32 x@0, y@4, z@8, intensity@16 (SNR [dB]), velocity@20 (radial [m/s],
  /// positive away), point_step 32, in the ROS sensor axes (x forward, y left, z up: our radar frame).
  kTiMmwave,
  /// reve/ekf_rio's: float32 x@0, y@4, z@8, snr_db@16, v_doppler_mps@20, noise_db@24, range@28,
  /// point_step 32, in reve's radar axes (x right, y forward along the boresight, z up): x = -y_ours,
  /// y = x_ours, z = z_ours, as reve maps a ti_mmwave_rospkg point.
  kRio,
};
/// "ti_mmwave" or "rio"; nullopt otherwise.
std::optional<BagCloudFormat> parse_bag_cloud_format(const std::string& name);

struct RosbagExportOptions {
  std::string bag;  ///< the file written
  BagCloudFormat format = BagCloudFormat::kTiMmwave;
  std::string radar_topic = "/ti_mmwave/radar_scan_pcl";
  std::string imu_topic = "/imu";
  std::string baro_topic = "/baro";                 ///< written when the dataset has a barometer
  std::string pose_topic = "/groundtruth/pose";    ///< T_world_body (empty: not written)
  std::string twist_topic = "/groundtruth/twist";  ///< body-frame velocities (empty: not written)
};

struct RosbagExportReport {
  std::size_t scans = 0, points = 0, imu = 0, baro = 0, poses = 0;
  std::string calibration;  ///< the calibration file written beside the bag
};

/// One scan in the layout asked for (header and bag time: the scan's time).
rosbag_raw::Cloud encode_point_cloud(const RadarScan& scan, BagCloudFormat format);

/// The calibration file's text: the radar's pose in the IMU frame (T_imu_radar = T_body_imu^-1
/// T_body_radar) as l_b_r_* and q_b_r_* (x, y, z, w) for reve's radar axes, the two topics and the radar
/// rate: what read_platform_calibration() reads back to T_imu_radar.
std::string platform_calibration_yaml(const Dataset& dataset, const RosbagExportOptions& options);

/// Where the calibration file goes: BAG's name with ".bag" replaced by ".calib.yaml".
std::string calibration_path_for(const std::string& bag);

/// Writes the bag and its calibration file. Ground-truth twists are finite differences of the ground-truth
/// poses (central, one-sided at the ends): linear and angular velocity in the body frame. Throws Error when
/// the bag cannot be written (or this build has no ROS bag support).
RosbagExportReport export_rosbag(const Dataset& dataset, const RosbagExportOptions& options);

}  // namespace mrio::hw
