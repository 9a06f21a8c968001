// The only translation unit that includes ROS headers; compiled as C++17 (see rosbag_reader.hpp).
#include "hardware/rosbag_reader.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include <stdexcept>

namespace mrio::hw {

bool rosbag_support() {
  return true;
}

namespace rosbag_raw {

namespace {

std::int64_t to_ns(const ros::Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1000000000LL + static_cast<std::int64_t>(t.nsec);
}

void open(rosbag::Bag& bag, const std::string& path) {
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(std::string("cannot read the bag: ") + e.what());
  }
}

}  // namespace

std::map<std::string, std::string> topics(const std::string& path) {
  rosbag::Bag bag;
  open(bag, path);
  std::map<std::string, std::string> out;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) out[c->topic] = c->datatype;
  return out;
}

Contents read(const std::string& path, const std::string& radar_topic, const std::string& imu_topic) {
  rosbag::Bag bag;
  open(bag, path);
  Contents out;
  std::vector<std::string> wanted{radar_topic};
  if (!imu_topic.empty()) wanted.push_back(imu_topic);
  try {
    rosbag::View view(bag, rosbag::TopicQuery(wanted));
    for (const rosbag::MessageInstance& m : view) {
      const std::int64_t bag_t = to_ns(m.getTime());
      if (m.getTopic() == radar_topic) {
        Cloud c;
        c.bag_t = bag_t;
        try {
          if (auto pc = m.instantiate<sensor_msgs::PointCloud2>()) {
            c.header_t = to_ns(pc->header.stamp);
            c.seq = pc->header.seq;
            c.height = pc->height;
            c.width = pc->width;
            c.point_step = pc->point_step;
            c.row_step = pc->row_step;
            c.big_endian = pc->is_bigendian != 0;
            for (const auto& f : pc->fields) c.fields.push_back({f.name, f.offset, f.datatype, f.count});
            c.data = pc->data;
          } else {
            c.error = "not a sensor_msgs/PointCloud2";
          }
        } catch (const std::exception& e) {
          c.error = std::string("cannot deserialize: ") + e.what();
        }
        out.clouds.push_back(std::move(c));
      } else {
        Imu s;
        s.bag_t = bag_t;
        try {
          if (auto im = m.instantiate<sensor_msgs::Imu>()) {
            s.header_t = to_ns(im->header.stamp);
            s.accel[0] = im->linear_acceleration.x;
            s.accel[1] = im->linear_acceleration.y;
            s.accel[2] = im->linear_acceleration.z;
            s.gyro[0] = im->angular_velocity.x;
            s.gyro[1] = im->angular_velocity.y;
            s.gyro[2] = im->angular_velocity.z;
          } else {
            s.error = "not a sensor_msgs/Imu";
          }
        } catch (const std::exception& e) {
          s.error = std::string("cannot deserialize: ") + e.what();
        }
        out.imu.push_back(std::move(s));
      }
    }
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(std::string("damaged bag: ") + e.what());
  }
  return out;
}

}  // namespace rosbag_raw
}  // namespace mrio::hw
