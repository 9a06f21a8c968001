#pragma once
/// ROS1 bags recorded with ti_mmwave_rospkg (sensor_msgs/PointCloud2 with x, y, z, intensity, velocity
/// fields) and an IMU (sensor_msgs/Imu), read with Debian's rosbag_storage library, into a dataset.
/// No ROS type appears here: rosbag_reader.cpp alone includes ROS headers and hands over plain structs.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "hardware/rosbag_reader.hpp"

namespace mrio::hw {

/// sensor_msgs/PointField's FLOAT32 datatype code.
constexpr std::uint8_t kPointFieldFloat32 = 7;

/// reve's radar axes (x right, y forward along the boresight, z up) from ours (x boresight, y left, z up):
/// p_rio = R_rio_radar() p_ours, i.e. x_rio = -y, y_rio = x, z_rio = z, as reve remaps a ti_mmwave_rospkg
/// point. The calibration reader, the rio cloud decoder and the exporter all use this one definition.
Eigen::Matrix3d R_rio_radar();

/// A platform calibration file in the style of the `reve` radar ego-velocity package: the radar's pose in
/// the IMU body frame (l_b_r_{x,y,z} [m]; q_b_r_{x,y,z,w} the rotation radar -> body) and, optionally, the
/// topic names and the nominal radar rate. reve and ekf_rio give q_b_r for their own radar axes (x right,
/// y forward along the boresight, z up), into which they first remap a ti_mmwave_rospkg point (x forward,
/// y left, z up: our radar frame) as x_rio = -y, y_rio = x, z_rio = z.
struct PlatformCalibration {
  /// Our radar frame (x forward) into the body frame: q_b_r composed with that remap.
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
  std::string imu_topic, radar_topic;  ///< empty when the file names none
  double radar_rate_hz = 0.0;          ///< 0 when not given
};

/// Reads a calibration file; every missing or malformed key is reported with file and line.
PlatformCalibration read_platform_calibration(const std::string& path);

/// What to import.
struct RosbagImportOptions {
  std::string bag;
  std::string radar_topic, imu_topic;        ///< imu_topic may be empty (radar only)
  std::string baro_topic;                    ///< sensor_msgs/FluidPressure; empty: no barometer
  std::optional<PlatformCalibration> calib;  ///< rig extrinsics (identity when absent)
};

/// Which clock a topic's messages were stamped with in the dataset.
struct TopicClock {
  std::string topic;
  std::size_t messages = 0;      ///< read from the bag
  std::size_t imported = 0;      ///< written to the dataset
  std::size_t rejected = 0;      ///< malformed or non-finite (each named in `problems`)
  std::size_t reordered = 0;     ///< dropped because their time did not increase
  bool header_stamps = false;    ///< true: header stamps moved onto the bag clock; false: bag receive time
  double header_to_bag_s = 0.0;  ///< median (bag time - header stamp) [s] when header stamps are used
  bool stamps_kept = false;      ///< header stamps used as they are (see apply_same_clock_rule())
  double jitter_s = 0.0;         ///< std of (bag time - stamp used) [s]
};

struct RosbagImportReport {
  TopicClock radar, imu, baro;
  std::size_t points = 0;
  std::size_t empty_scans = 0;
  /// Median time from a radar scan to the IMU sample nearest to it [s] (the paper's nearest-IMU pairing).
  double radar_to_nearest_imu_s = 0.0;
  std::vector<std::string> problems;  ///< "topic #index (t=...): what", one per skipped message
};

/// Header stamps this close to the receive clock are on it already: the difference is transport latency [s].
constexpr double kSameClockTolerance_s = 0.02;

/// How one topic's messages are put on the receive clock: the rule import_rosbag() applies to a whole bag and
/// the ROS node (hardware/ros_odometry) to a stream's first messages.
struct ClockRule {
  bool header_stamps = false;          ///< every message had a stamp: stamps moved by `header_to_receive`
  std::int64_t header_to_receive = 0;  ///< median (receive time - stamp) [ns]
  bool kept = false;                   ///< both topics on one clock already: stamps used as they are
  /// A message's time: its stamp moved by the offset, or its receive time.
  std::int64_t time(std::int64_t receive, std::int64_t stamp) const {
    return header_stamps ? stamp + header_to_receive : receive;
  }
};

/// A topic's rule from its (receive time, header stamp) pairs [ns]: header stamps when every message has one,
/// moved by the median offset; the receive time otherwise. A receive time of 0 (a ROS clock that had not
/// started) says nothing about the offset and is left out of the median.
ClockRule choose_clock_rule(const std::vector<std::pair<std::int64_t, std::int64_t>>& receive_stamp);

/// The rule for the pair: when both topics carry header stamps within kSameClockTolerance_s of the receive
/// clock, both are on one clock already and keep their stamps as they are (offsets 0, `kept`); otherwise
/// each stays moved onto the receive clock by its own offset.
void apply_same_clock_rule(ClockRule& radar, ClockRule& imu);

/// The bag's topics of one message type (e.g. "sensor_msgs/FluidPressure"), sorted. Throws Error on an
/// unreadable bag.
std::vector<std::string> topics_of_type(const std::string& bag, const std::string& type);

/// Header stamps of two topics whose offsets to the receive clock differ by less than this are on one sensor
/// clock (the same epoch) [s]: the barometer then takes the IMU's offset, so that the two keep their relative timing.
constexpr double kSameSensorClockTolerance_s = 1.0;

/// Reads the bag. The barometer, when one is named, follows the IMU's clock where its stamps share the IMU's
/// epoch (kSameSensorClockTolerance_s), its own rule otherwise. The radar and the IMU go onto one clock, the bag's receive time: a topic whose header stamps are
/// all set keeps their spacing and is moved by its median offset to the receive time (its sensor clock may
/// run on another epoch); a topic with unset stamps (ti_mmwave_rospkg leaves them 0) takes the receive
/// time (choose_clock_rule()). Both topics stamped on the receive clock already keep their stamps
/// (apply_same_clock_rule()). A malformed message is skipped and reported; the rest is kept. Throws Error on
/// an unreadable bag, a missing topic, or a topic of the wrong type.
Dataset import_rosbag(const RosbagImportOptions& options, RosbagImportReport* report = nullptr);

/// The same on contents already read (what import_rosbag() does after reading; tests feed it directly).
Dataset import_rosbag_contents(const rosbag_raw::Contents& contents, const RosbagImportOptions& options,
                               RosbagImportReport* report = nullptr);

/// The dataset.yaml fields of a ROS recording (a bag imported, or a stream the ROS node recorded): the radar's
/// rate is the calibration's where it gives one, else `radar_rate_hz` (10 Hz when that is not positive), the
/// IMU's `imu_rate_hz`, the rig the calibration's (identity without one), the IMU noise unknown (zeros, so the
/// pipeline keeps its defaults). Provenance is left to the caller.
DatasetInfo recording_info(const std::optional<PlatformCalibration>& calib, double radar_rate_hz, double imu_rate_hz);

/// Decodes one PointCloud2 into `scan`'s detections: ti_mmwave_rospkg's layout (float32 x, y, z, velocity
/// and, optionally, intensity as SNR [dB]) or reve's rio layout (x, y, z, v_doppler_mps, optionally snr_db
/// and noise_db, in reve's radar axes x right, y boresight, z up; mapped back to ours). Points with a
/// non-finite value are dropped and counted. Returns what is wrong with a malformed message (nothing
/// decoded then), or an empty string.
std::string decode_point_cloud(const rosbag_raw::Cloud& cloud, RadarScan& scan, std::size_t& non_finite);

}  // namespace mrio::hw
