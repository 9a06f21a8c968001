#pragma once
/// The raw contents of a ROS1 bag's radar, IMU and barometer topics, as plain structs. This header is C++17 and free of
/// ROS and milli-rio types: Debian's ROS message headers do not compile as C++20 (they use
/// std::allocator<void>::rebind), so rosbag_reader.cpp alone is built as C++17 and everything else
/// (validation, decoding, clocks) happens in rosbag_import.cpp on these structs.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mrio::hw {

/// True when this build has ROS bag support (Debian's librosbag-storage-dev was found).
bool rosbag_support();

namespace rosbag_raw {

/// sensor_msgs/PointField.
struct Field {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;  ///< 7: FLOAT32
  std::uint32_t count = 0;
};

/// sensor_msgs/PointCloud2 with its receive time.
struct Cloud {
  std::int64_t bag_t = 0, header_t = 0;  ///< receive time and header stamp [ns]
  std::uint32_t seq = 0, height = 0, width = 0, point_step = 0, row_step = 0;
  bool big_endian = false;
  std::vector<Field> fields;
  std::vector<std::uint8_t> data;
  std::string error;  ///< non-empty when the message could not be deserialized
};

/// sensor_msgs/Imu with its receive time.
struct Imu {
  std::int64_t bag_t = 0, header_t = 0;
  double accel[3] = {0, 0, 0};  ///< linear_acceleration [m/s^2]
  double gyro[3] = {0, 0, 0};   ///< angular_velocity [rad/s]
  std::string error;
};

/// sensor_msgs/FluidPressure with its receive time.
struct Pressure {
  std::int64_t bag_t = 0, header_t = 0;
  double pressure_pa = 0.0;  ///< fluid_pressure [Pa]
  double variance = 0.0;     ///< [Pa^2], 0: unknown
  std::string error;
};

struct Contents {
  std::vector<Cloud> clouds;
  std::vector<Imu> imu;
  std::vector<Pressure> baro;
};

/// geometry_msgs/PoseStamped.
struct Pose {
  std::int64_t t = 0;           ///< header stamp and bag time [ns]
  double p[3] = {0, 0, 0};      ///< position [m]
  double q[4] = {0, 0, 0, 1};   ///< orientation x, y, z, w
};

/// geometry_msgs/TwistStamped.
struct Twist {
  std::int64_t t = 0;
  double linear[3] = {0, 0, 0};   ///< [m/s]
  double angular[3] = {0, 0, 0};  ///< [rad/s]
};

/// A new bag's contents: each list goes on its topic (an empty topic: the list is left out). Clouds and
/// IMU samples are written at their bag_t with their header_t as the header stamp; poses and twists at t.
struct Output {
  std::string radar_topic, imu_topic, pose_topic, twist_topic, baro_topic;
  std::string radar_frame_id, imu_frame_id, pose_frame_id, twist_frame_id, baro_frame_id;
  std::vector<Cloud> clouds;
  std::vector<Imu> imu;
  std::vector<Pressure> baro;  ///< written at bag_t with header_t as the stamp
  std::vector<Pose> poses;
  std::vector<Twist> twists;
};

/// Writes a new bag (replacing the file), every message in time order (equal times: radar, IMU, pose,
/// twist, barometer). Throws std::runtime_error when the file cannot be written or a time is not a ROS time (> 0).
void write(const std::string& bag, const Output& out);

/// Topic -> message type of every connection in the bag. Throws std::runtime_error on an unreadable bag.
std::map<std::string, std::string> topics(const std::string& bag);

/// Every message of the topics in bag order (imu_topic and baro_topic may be empty). Throws std::runtime_error
/// on an unreadable or damaged bag.
Contents read(const std::string& bag, const std::string& radar_topic, const std::string& imu_topic,
              const std::string& baro_topic = "");

}  // namespace rosbag_raw
}  // namespace mrio::hw
