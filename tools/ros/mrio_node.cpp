// mrio_ros: the milli-rio pipeline as a ROS1 node (docs/ros.md). The ROS side only: messages are copied into
// rosbag_raw structs stamped with their receive time and handed to hw::RosOdometry, which owns the clocks,
// the pipeline and the recording. Compiled as C++17 (Debian's ROS headers do not compile as C++20).
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <exception>
#include <memory>
#include <string>

#include "hardware/detail/ros_messages.hpp"
#include "hardware/ros_odometry.hpp"

namespace {

using mrio::hw::rosbag_raw::from_ns;
using mrio::hw::rosbag_raw::set_xyz;
using mrio::hw::rosbag_raw::to_ns;

std::atomic<bool> g_stop{false};

void on_signal(int) {
  g_stop = true;
}

class Node {
 public:
  Node(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    mrio::hw::RosOdometryOptions o;
    pnh.param<std::string>("variant", o.variant, "milli-rio");
    pnh.param<std::string>("config", o.config_file, "");
    pnh.param<std::string>("calibration", o.calibration_file, "");
    pnh.param<std::string>("platform_calib", o.platform_calib_file, "");
    pnh.param<std::string>("record_dir", o.record_dir, "");
    pnh.param<double>("clock_window", o.clock_window_s, 1.0);
    // Topics: the parameters, else the ones the platform calibration names, else ti_mmwave_rospkg's and /imu.
    std::array<std::string, 2> from_calib;
    if (!o.platform_calib_file.empty()) from_calib = mrio::hw::calibration_topics(o.platform_calib_file);
    pnh.param<std::string>("radar_topic", o.radar_topic,
                           from_calib[0].empty() ? "/ti_mmwave/radar_scan_pcl" : from_calib[0]);
    pnh.param<std::string>("imu_topic", o.imu_topic, from_calib[1].empty() ? "/imu" : from_calib[1]);
    pnh.param<std::string>("world_frame", world_frame_, "odom");
    pnh.param<std::string>("body_frame", body_frame_, "base_link");
    pnh.param<bool>("publish_tf", publish_tf_, true);
    pnh.param<int>("map_every", map_every_, 10);
    odometry_ = std::make_unique<mrio::hw::RosOdometry>(o);
    ROS_DEBUG("mrio: resolved configuration:\n%s", odometry_->config_yaml().c_str());
    odom_pub_ = pnh.advertise<nav_msgs::Odometry>("odometry", 100);
    revised_pub_ = pnh.advertise<nav_msgs::Odometry>("odometry_revised", 100);
    map_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("map", 2, true);
    if (publish_tf_) tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
    radar_sub_ = nh.subscribe(o.radar_topic, 200, &Node::on_cloud, this, ros::TransportHints().tcpNoDelay());
    if (!o.imu_topic.empty())
      imu_sub_ = nh.subscribe(o.imu_topic, 4000, &Node::on_imu, this, ros::TransportHints().tcpNoDelay());
    ROS_INFO("mrio: variant %s, radar %s, IMU %s, poses on %s", o.variant.c_str(), o.radar_topic.c_str(),
             o.imu_topic.empty() ? "(none)" : o.imu_topic.c_str(), odom_pub_.getTopic().c_str());
  }

  /// The end of the stream: the buffered scans, the last map, a summary.
  void finish() {
    publish(odometry_->finish());
    publish_map();
    report();
    ROS_INFO("mrio: %s", odometry_->summary().c_str());
  }

 private:
  void on_cloud(const sensor_msgs::PointCloud2::ConstPtr& pc) {
    publish(odometry_->add_cloud(mrio::hw::rosbag_raw::to_cloud(*pc, to_ns(ros::Time::now()))));
    if (map_every_ > 0 && ++scans_ % map_every_ == 0) publish_map();
    report();
  }

  void on_imu(const sensor_msgs::Imu::ConstPtr& m) {
    publish(odometry_->add_imu(mrio::hw::rosbag_raw::to_imu(*m, to_ns(ros::Time::now()))));
    report();
  }

  void publish(const std::vector<mrio::hw::RosPose>& poses) {
    for (const auto& p : poses) {
      nav_msgs::Odometry o;
      o.header.stamp = from_ns(p.t_ns);
      o.header.frame_id = world_frame_;
      o.child_frame_id = body_frame_;
      set_xyz(o.pose.pose.position, p.p.data());
      set_xyz(o.pose.pose.orientation, p.q.data());
      o.pose.pose.orientation.w = p.q[3];
      std::copy(p.pose_covariance.begin(), p.pose_covariance.end(), o.pose.covariance.begin());
      set_xyz(o.twist.twist.linear, p.v_body.data());
      set_xyz(o.twist.twist.angular, p.omega_body.data());
      // The twist's covariance is not estimated: -1 on its diagonal says so.
      for (int i = 0; i < 6; ++i) o.twist.covariance[static_cast<std::size_t>(7 * i)] = -1.0;
      if (p.revised) {  // a past scan's pose again, after the filter went back: not the current pose
        revised_pub_.publish(o);
        continue;
      }
      odom_pub_.publish(o);
      if (publish_tf_) {
        geometry_msgs::TransformStamped t;
        t.header = o.header;
        t.child_frame_id = body_frame_;
        set_xyz(t.transform.translation, p.p.data());
        t.transform.rotation = o.pose.pose.orientation;
        tf2_msgs::TFMessage tf;
        tf.transforms.push_back(t);
        tf_pub_.publish(tf);
      }
      last_stamp_ = o.header.stamp;
    }
  }

  void publish_map() {
    const std::vector<float> xyz = odometry_->map_xyz();
    sensor_msgs::PointCloud2 pc;
    pc.header.stamp = last_stamp_;
    pc.header.frame_id = world_frame_;
    pc.height = 1;
    pc.width = static_cast<std::uint32_t>(xyz.size() / 3);
    for (std::uint32_t k = 0; k < 3; ++k) {
      sensor_msgs::PointField f;
      f.name = std::string(1, static_cast<char>('x' + k));
      f.offset = 4 * k;
      f.datatype = sensor_msgs::PointField::FLOAT32;
      f.count = 1;
      pc.fields.push_back(f);
    }
    pc.is_bigendian = false;
    pc.point_step = 12;
    pc.row_step = 12 * pc.width;
    pc.is_dense = true;
    pc.data.resize(xyz.size() * sizeof(float));
    if (!xyz.empty()) std::memcpy(pc.data.data(), xyz.data(), pc.data.size());
    map_pub_.publish(pc);
  }

  void report() {
    for (const std::string& p : odometry_->take_problems()) ROS_WARN("mrio: %s", p.c_str());
  }

  std::unique_ptr<mrio::hw::RosOdometry> odometry_;
  ros::Publisher revised_pub_;
  std::string world_frame_, body_frame_;
  bool publish_tf_ = true;
  int map_every_ = 10;
  long scans_ = 0;
  ros::Time last_stamp_;
  ros::Publisher odom_pub_, map_pub_, tf_pub_;
  ros::Subscriber radar_sub_, imu_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  // Our own SIGINT handler: the stream's end (the buffered scans) is still published before the node leaves.
  ros::init(argc, argv, "mrio", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ros::NodeHandle nh, pnh("~");
  try {
    Node node(nh, pnh);
    while (!g_stop && ros::ok()) {
      ros::spinOnce();
      ros::WallDuration(0.001).sleep();
    }
    ros::spinOnce();  // what arrived with the signal
    node.finish();
    // Give the subscribers the last messages before the connections close.
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(0.5);
    while (ros::WallTime::now() < until) {
      ros::spinOnce();
      ros::WallDuration(0.01).sleep();
    }
  } catch (const std::exception& e) {
    ROS_FATAL("mrio: %s", e.what());
    ros::shutdown();
    return 1;
  }
  ros::shutdown();
  return 0;
}
