// The only translation unit that includes ROS headers; compiled as C++17 (see rosbag_reader.hpp).
#include "hardware/rosbag_reader.hpp"
#include "hardware/detail/ros_messages.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/FluidPressure.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace mrio::hw {

bool rosbag_support() {
  return true;
}

namespace rosbag_raw {

namespace {

void set_header(std_msgs::Header& h, std::uint32_t seq, const ros::Time& stamp, const std::string& frame_id) {
  h.seq = seq;
  h.stamp = stamp;
  h.frame_id = frame_id;
}

ros::Time to_ros(std::int64_t ns, const char* what) {
  if (ns <= 0) {
    throw std::runtime_error(std::string(what) + " at " + std::to_string(ns) +
                             " ns is not a ROS time (bags need times after 1970-01-01)");
  }
  return from_ns(ns);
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

Contents read(const std::string& path, const std::string& radar_topic, const std::string& imu_topic,
              const std::string& baro_topic) {
  rosbag::Bag bag;
  open(bag, path);
  Contents out;
  std::vector<std::string> wanted{radar_topic};
  if (!imu_topic.empty()) wanted.push_back(imu_topic);
  if (!baro_topic.empty()) wanted.push_back(baro_topic);
  try {
    rosbag::View view(bag, rosbag::TopicQuery(wanted));
    for (const rosbag::MessageInstance& m : view) {
      const std::int64_t bag_t = to_ns(m.getTime());
      if (m.getTopic() == radar_topic) {
        Cloud c;
        c.bag_t = bag_t;
        try {
          if (auto pc = m.instantiate<sensor_msgs::PointCloud2>()) {
            c = to_cloud(*pc, bag_t);
          } else {
            c.error = "not a sensor_msgs/PointCloud2";
          }
        } catch (const std::exception& e) {
          c.error = std::string("cannot deserialize: ") + e.what();
        }
        out.clouds.push_back(std::move(c));
      } else if (!baro_topic.empty() && m.getTopic() == baro_topic) {
        Pressure p;
        p.bag_t = bag_t;
        try {
          if (auto fp = m.instantiate<sensor_msgs::FluidPressure>()) {
            p.header_t = to_ns(fp->header.stamp);
            p.pressure_pa = fp->fluid_pressure;
            p.variance = fp->variance;
          } else {
            p.error = "not a sensor_msgs/FluidPressure";
          }
        } catch (const std::exception& e) {
          p.error = std::string("cannot deserialize: ") + e.what();
        }
        out.baro.push_back(std::move(p));
      } else {
        Imu s;
        s.bag_t = bag_t;
        try {
          if (auto im = m.instantiate<sensor_msgs::Imu>()) {
            s = to_imu(*im, bag_t);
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

void write(const std::string& path, const Output& out) {
  // Every message by (time, kind, index), so that the bag is in time order whatever the lists hold.
  std::vector<std::tuple<std::int64_t, int, std::size_t>> order;
  auto add = [&](const std::string& topic, int kind, std::size_t n, auto time_of) {
    if (topic.empty()) return;
    for (std::size_t i = 0; i < n; ++i) order.emplace_back(time_of(i), kind, i);
  };
  add(out.radar_topic, 0, out.clouds.size(), [&](std::size_t i) { return out.clouds[i].bag_t; });
  add(out.imu_topic, 1, out.imu.size(), [&](std::size_t i) { return out.imu[i].bag_t; });
  add(out.pose_topic, 2, out.poses.size(), [&](std::size_t i) { return out.poses[i].t; });
  add(out.twist_topic, 3, out.twists.size(), [&](std::size_t i) { return out.twists[i].t; });
  add(out.baro_topic, 4, out.baro.size(), [&](std::size_t i) { return out.baro[i].bag_t; });
  std::sort(order.begin(), order.end());
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Write);
    for (const auto& [t, kind, i] : order) {
      const ros::Time bag_t = to_ros(t, "a message");
      if (kind == 0) {
        const Cloud& c = out.clouds[i];
        sensor_msgs::PointCloud2 m;
        set_header(m.header, c.seq, to_ros(c.header_t, "a radar header stamp"), out.radar_frame_id);
        m.height = c.height;
        m.width = c.width;
        for (const Field& f : c.fields) {
          sensor_msgs::PointField pf;
          pf.name = f.name;
          pf.offset = f.offset;
          pf.datatype = f.datatype;
          pf.count = f.count;
          m.fields.push_back(pf);
        }
        m.is_bigendian = c.big_endian;
        m.point_step = c.point_step;
        m.row_step = c.row_step;
        m.data = c.data;
        m.is_dense = true;
        bag.write(out.radar_topic, bag_t, m);
      } else if (kind == 1) {
        const Imu& s = out.imu[i];
        sensor_msgs::Imu m;
        set_header(m.header, static_cast<std::uint32_t>(i), to_ros(s.header_t, "an IMU header stamp"), out.imu_frame_id);
        m.orientation_covariance[0] = -1.0;  // no orientation (REP 145)
        set_xyz(m.angular_velocity, s.gyro);
        set_xyz(m.linear_acceleration, s.accel);
        bag.write(out.imu_topic, bag_t, m);
      } else if (kind == 2) {
        const Pose& p = out.poses[i];
        geometry_msgs::PoseStamped m;
        set_header(m.header, static_cast<std::uint32_t>(i), bag_t, out.pose_frame_id);
        set_xyz(m.pose.position, p.p);
        set_xyz(m.pose.orientation, p.q);
        m.pose.orientation.w = p.q[3];
        bag.write(out.pose_topic, bag_t, m);
      } else if (kind == 4) {
        const Pressure& p = out.baro[i];
        sensor_msgs::FluidPressure m;
        set_header(m.header, static_cast<std::uint32_t>(i), to_ros(p.header_t, "a barometer header stamp"),
                   out.baro_frame_id);
        m.fluid_pressure = p.pressure_pa;
        m.variance = p.variance;
        bag.write(out.baro_topic, bag_t, m);
      } else {
        const Twist& w = out.twists[i];
        geometry_msgs::TwistStamped m;
        set_header(m.header, static_cast<std::uint32_t>(i), bag_t, out.twist_frame_id);
        set_xyz(m.twist.linear, w.linear);
        set_xyz(m.twist.angular, w.angular);
        bag.write(out.twist_topic, bag_t, m);
      }
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(std::string("cannot write the bag: ") + e.what());
  }
}

}  // namespace rosbag_raw
}  // namespace mrio::hw
