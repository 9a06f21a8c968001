#pragma once
/// ROS messages into the plain structs of hardware/rosbag_reader.hpp, for the two translation units that see
/// ROS types (rosbag_reader.cpp and tools/ros/mrio_node.cpp; both C++17). Not installed: it needs ROS headers.

#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include <cstdint>

#include "hardware/rosbag_reader.hpp"

namespace mrio::hw::rosbag_raw {

inline std::int64_t to_ns(const ros::Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1000000000LL + static_cast<std::int64_t>(t.nsec);
}

/// Nanoseconds since the epoch (>= 0) as a ROS time.
inline ros::Time from_ns(std::int64_t ns) {
  ros::Time t;
  t.sec = static_cast<std::uint32_t>(ns / 1000000000LL);
  t.nsec = static_cast<std::uint32_t>(ns % 1000000000LL);
  return t;
}

/// x, y, z of any ROS vector-like message (Point, Vector3, Quaternion's first three) from three doubles.
template <class Vector3>
void set_xyz(Vector3& v, const double* a) {
  v.x = a[0];
  v.y = a[1];
  v.z = a[2];
}

/// The cloud's layout and bytes; `bag_t` is the time it was received.
inline Cloud to_cloud(const sensor_msgs::PointCloud2& pc, std::int64_t bag_t) {
  Cloud c;
  c.bag_t = bag_t;
  c.header_t = to_ns(pc.header.stamp);
  c.seq = pc.header.seq;
  c.height = pc.height;
  c.width = pc.width;
  c.point_step = pc.point_step;
  c.row_step = pc.row_step;
  c.big_endian = pc.is_bigendian != 0;
  for (const auto& f : pc.fields) c.fields.push_back({f.name, f.offset, f.datatype, f.count});
  c.data = pc.data;
  return c;
}

/// The sample's rates and specific force; `bag_t` is the time it was received.
inline Imu to_imu(const sensor_msgs::Imu& m, std::int64_t bag_t) {
  Imu s;
  s.bag_t = bag_t;
  s.header_t = to_ns(m.header.stamp);
  s.accel[0] = m.linear_acceleration.x;
  s.accel[1] = m.linear_acceleration.y;
  s.accel[2] = m.linear_acceleration.z;
  s.gyro[0] = m.angular_velocity.x;
  s.gyro[1] = m.angular_velocity.y;
  s.gyro[2] = m.angular_velocity.z;
  return s;
}

}  // namespace mrio::hw::rosbag_raw
