// The ROS node's estimator side without ROS: messages as the node hands them over (receive time in bag_t),
// against the importer and mrio run on the same messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "estimator/pipeline.hpp"
#include "estimator/runner.hpp"
#include "hardware/ros_odometry.hpp"
#include "hardware/rosbag_export.hpp"
#include "hardware/rosbag_import.hpp"
#include "sim/scenario.hpp"
#include "tests/support/scenario_cache.hpp"

namespace mrio::hw {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kSecond = 1'000'000'000;

rosbag_raw::Imu make_imu(std::int64_t bag_t, std::int64_t header_t, const ImuSample& s) {
  rosbag_raw::Imu m;
  m.bag_t = bag_t;
  m.header_t = header_t;
  for (int k = 0; k < 3; ++k) {
    m.accel[k] = s.accel[k];
    m.gyro[k] = s.gyro[k];
  }
  return m;
}

/// One message as it arrives: its receive time, and which topic.
struct Arrival {
  std::int64_t receive;
  bool radar;
  std::size_t index;
};

// simulate(default_fast, 2), kept in the build folder for this build of the simulator (scenario_cache.hpp).
const Dataset& simulated() {
  static const Dataset ds =
      test::cached_simulation(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml").dataset;
  return ds;
}

std::string write_calibration(const Dataset& ds, const std::string& name) {
  const std::string path = std::string(MRIO_BINARY_DIR) + "/" + name + ".calib.yaml";
  std::ofstream(path) << platform_calibration_yaml(ds, {});
  return path;
}

TEST(RosOdometry, AStreamOfAnExportedBagGivesMrioRunsPosesOnItsImport) {
  // GIVEN a simulated run as export-rosbag writes it (header stamps = the data's times) and the importer's
  // dataset of those messages, run as mrio run runs it
  const Dataset& ds = simulated();
  const std::string calib = write_calibration(ds, "ros_odometry_export");
  rosbag_raw::Contents bag;
  for (const auto& s : ds.radar) bag.clouds.push_back(encode_point_cloud(s, BagCloudFormat::kTiMmwave));
  for (const auto& s : ds.imu) bag.imu.push_back(make_imu(s.t, s.t, s));
  RosbagImportOptions io;
  io.bag = "exported.bag";
  io.radar_topic = "/radar";
  io.imu_topic = "/imu";
  io.calib = read_platform_calibration(calib);
  const Dataset imported = import_rosbag_contents(bag, io);
  const RunResult offline = run_dataset(imported, variant_config("milli-rio", run_base_config(imported, "", "")));

  // WHEN the same messages reach the node with 0.1-4 ms of transport latency each, so that scans and IMU
  // samples interleave differently from their times
  RosOdometryOptions o;
  o.platform_calib_file = calib;
  o.radar_topic = "/radar";
  o.imu_topic = "/imu";
  o.record_dir = std::string(MRIO_BINARY_DIR) + "/ros_odometry_record";
  fs::remove_all(o.record_dir);
  RosOdometry node(o);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> latency(100'000, 4'000'000);
  std::vector<Arrival> arrivals;
  for (std::size_t i = 0; i < bag.clouds.size(); ++i) arrivals.push_back({bag.clouds[i].bag_t + latency(rng), true, i});
  for (std::size_t i = 0; i < bag.imu.size(); ++i) arrivals.push_back({bag.imu[i].bag_t + latency(rng), false, i});
  std::stable_sort(arrivals.begin(), arrivals.end(), [](const Arrival& a, const Arrival& b) { return a.receive < b.receive; });
  int reordered = 0;
  std::vector<RosPose> poses;
  for (std::size_t k = 0; k < arrivals.size(); ++k) {
    const Arrival& a = arrivals[k];
    if (k > 0 && a.radar != arrivals[k - 1].radar) {
      const std::int64_t t = a.radar ? bag.clouds[a.index].header_t : bag.imu[a.index].header_t;
      const Arrival& p = arrivals[k - 1];
      if (t < (p.radar ? bag.clouds[p.index].header_t : bag.imu[p.index].header_t)) ++reordered;
    }
    std::vector<RosPose> out;
    if (a.radar) {
      rosbag_raw::Cloud c = bag.clouds[a.index];
      c.bag_t = a.receive;
      out = node.add_cloud(c);
    } else {
      rosbag_raw::Imu m = bag.imu[a.index];
      m.bag_t = a.receive;
      out = node.add_imu(m);
    }
    poses.insert(poses.end(), out.begin(), out.end());
  }
  const std::vector<RosPose> rest = node.finish();
  poses.insert(poses.end(), rest.begin(), rest.end());
  ASSERT_GT(reordered, 10) << "the latencies should interleave the topics out of time order";

  // THEN it keeps the stamps (they are on the receive clock within the latency), and every pose equals the
  // offline run's, time and numbers
  EXPECT_NE(node.summary().find("/radar: header stamps as they are"), std::string::npos) << node.summary();
  ASSERT_EQ(poses.size(), offline.poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const StampedPose& want = offline.estimate.poses()[i];  // what estimate.tum holds
    ASSERT_EQ(poses[i].t_ns, want.t) << i;
    EXPECT_EQ(poses[i].p[0], want.p_world.x()) << i;
    EXPECT_EQ(poses[i].p[2], want.p_world.z()) << i;
    EXPECT_EQ(poses[i].q[0], want.q_world_body.x()) << i;
    EXPECT_EQ(poses[i].q[3], want.q_world_body.w()) << i;
  }
  // AND the velocity goes out in the body frame, and the covariance about the world's axes stays symmetric
  const PoseEstimate& last = offline.poses.back();
  const Eigen::Vector3d v_body = last.T_world_body.linear().transpose() * last.v_world;
  EXPECT_NEAR(poses.back().v_body[0], v_body.x(), 1e-12);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(poses.back().pose_covariance[6 * i + j], poses.back().pose_covariance[6 * j + i], 1e-15);
  // AND the recording is the imported dataset, which mrio run turns into the same poses
  const Dataset recorded = read_dataset(o.record_dir);
  ASSERT_EQ(recorded.radar.size(), imported.radar.size());
  ASSERT_EQ(recorded.imu.size(), imported.imu.size());
  EXPECT_EQ(recorded.radar[5].t, imported.radar[5].t);
  EXPECT_EQ(recorded.radar[5].detections.size(), imported.radar[5].detections.size());
  EXPECT_EQ(recorded.imu.back().t, imported.imu.back().t);
  EXPECT_TRUE(recorded.info.rig.T_body_radar.isApprox(imported.info.rig.T_body_radar, 1e-12));
}

TEST(RosOdometry, UnsetRadarStampsTakeTheReceiveTimeAndAnotherImuClockIsMoved) {
  // GIVEN clouds with unset stamps (ti_mmwave_rospkg) and an IMU stamped 1000 s behind the receive clock
  const Dataset& ds = simulated();
  RosOdometryOptions o;
  o.radar_topic = "/radar";
  o.imu_topic = "/imu";
  o.record_dir = std::string(MRIO_BINARY_DIR) + "/ros_odometry_clocks";
  fs::remove_all(o.record_dir);
  RosOdometry node(o);
  std::size_t k = 0;
  std::size_t poses = 0;
  for (const auto& s : ds.imu) {
    while (k < ds.radar.size() && ds.radar[k].t <= s.t) {
      rosbag_raw::Cloud c = encode_point_cloud(ds.radar[k++], BagCloudFormat::kTiMmwave);
      c.header_t = 0;
      poses += node.add_cloud(c).size();
    }
    poses += node.add_imu(make_imu(s.t + 2'000'000, s.t - 1000 * kSecond, s)).size();
  }
  poses += node.finish().size();
  // THEN the radar keeps its receive times and the IMU is moved by its offset (1000 s + 2 ms of latency)
  const std::string summary = node.summary();
  EXPECT_NE(summary.find("/radar: receive time"), std::string::npos) << summary;
  EXPECT_NE(summary.find("/imu: header stamps + 1000.002"), std::string::npos) << summary;
  EXPECT_EQ(poses, ds.radar.size()) << summary;
  const Dataset recorded = read_dataset(o.record_dir);
  ASSERT_EQ(recorded.imu.size(), ds.imu.size());
  EXPECT_EQ(recorded.imu[10].t, ds.imu[10].t + 2'000'000);
  EXPECT_EQ(recorded.radar[10].t, ds.radar[10].t);
}

TEST(RosOdometry, BadMessagesAreDroppedWithTheirReasonAndTheRestKept) {
  // GIVEN a stream with a cut cloud, a NaN IMU sample, a scan going back in time, and a scan received before
  // the ROS clock started (receive time 0, no stamp)
  const Dataset& ds = simulated();
  RosOdometryOptions o;
  o.radar_topic = "/radar";
  o.imu_topic = "/imu";
  RosOdometry node(o);
  std::size_t k = 0, i = 0, poses = 0;
  std::vector<std::string> problems;
  for (const auto& s : ds.imu) {
    while (k < ds.radar.size() && ds.radar[k].t <= s.t) {
      rosbag_raw::Cloud c = encode_point_cloud(ds.radar[k], BagCloudFormat::kTiMmwave);
      c.header_t = 0;
      if (k == 0) c.bag_t = 0;                         // before the clock
      if (k == 30) c.data.resize(5);                   // cut
      if (k == 40) c.bag_t = ds.radar[38].t;           // back in time
      poses += node.add_cloud(c).size();
      ++k;
    }
    ImuSample bad = s;
    if (i++ == 500) bad.gyro.x() = NAN;
    poses += node.add_imu(make_imu(s.t, s.t, bad)).size();
    for (auto& p : node.take_problems()) problems.push_back(p);
  }
  poses += node.finish().size();
  for (auto& p : node.take_problems()) problems.push_back(p);
  // THEN exactly those four are dropped, each named with its topic, index and reason; every other scan posed
  ASSERT_EQ(problems.size(), 4u) << node.summary();
  auto has = [&](const std::string& a, const std::string& b) {
    return std::any_of(problems.begin(), problems.end(), [&](const std::string& p) {
      return p.find(a) != std::string::npos && p.find(b) != std::string::npos;
    });
  };
  EXPECT_TRUE(has("/radar message 0 ", "the ROS clock had not started"));
  EXPECT_TRUE(has("/radar message 30 ", "data holds 5 bytes"));
  EXPECT_TRUE(has("/radar message 40 ", "its time does not increase"));
  EXPECT_TRUE(has("/imu message 500 ", "non-finite"));
  EXPECT_EQ(poses, ds.radar.size() - 3);
  EXPECT_NE(node.summary().find("(" + std::to_string(ds.radar.size() - 3) + " fed, 3 dropped)"), std::string::npos)
      << node.summary();
}

TEST(RosOdometry, ARadarOnlyStreamAndAStreamShorterThanTheWindowAreStillPosed) {
  const Dataset& ds = simulated();
  RosOdometryOptions o;
  o.variant = "icp";
  o.radar_topic = "/radar";  // no IMU topic: radar only
  o.clock_window_s = 1e6;    // never full: the clocks are chosen at the end
  RosOdometry node(o);
  std::size_t poses = 0;
  for (const auto& s : ds.radar) poses += node.add_cloud(encode_point_cloud(s, BagCloudFormat::kTiMmwave)).size();
  EXPECT_EQ(poses, 0u);
  poses += node.finish().size();
  EXPECT_GT(poses, ds.radar.size() / 2) << node.summary();
}

TEST(RosOdometry, BadConfigurationNamesTheFileOrTheVariant) {
  auto error_of = [](const RosOdometryOptions& o) -> std::string {
    try {
      RosOdometry node(o);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  };
  RosOdometryOptions o;
  o.config_file = "/no/such/config.yaml";
  const std::string config = error_of(o);
  EXPECT_NE(config.find("/no/such/config.yaml"), std::string::npos) << config;
  o = {};
  o.variant = "bogus";
  const std::string variant = error_of(o);
  EXPECT_NE(variant.find("milli-rio-doppler"), std::string::npos) << variant;
}

}  // namespace
}  // namespace mrio::hw
