// ROS bag import: PointCloud2 decoding and validation on hand-made messages, the clock rules, the calibration
// file, and the real ti_mmwave_rospkg recording from ../shared/data/real.
#include <gtest/gtest.h>

#include "estimator/geometry.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "estimator/error.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/runner.hpp"
#include "hardware/rosbag_export.hpp"
#include "hardware/rosbag_import.hpp"
#include "hardware/tlv.hpp"

namespace mrio::hw {
namespace {

const std::string kRealDir = std::string(MRIO_SOURCE_DIR) + "/../shared/data/real/";
const std::string kBag = kRealDir + "ti_mmwave_rospkg_demo.bag";
const std::string kCalib = kRealDir + "ti_mmwave_rospkg_demo.calib.yaml";

void put_float(std::vector<std::uint8_t>& data, std::size_t at, float v, bool big_endian = false) {
  std::uint8_t b[4];
  std::memcpy(b, &v, 4);
  if (big_endian) {
    std::swap(b[0], b[3]);
    std::swap(b[1], b[2]);
  }
  std::memcpy(data.data() + at, b, 4);
}

/// A ti_mmwave_rospkg-style cloud: x@0 y@4 z@8 intensity@16 velocity@20, point_step 32.
rosbag_raw::Cloud make_cloud(const std::vector<std::array<float, 5>>& pts, bool big_endian = false) {
  rosbag_raw::Cloud c;
  c.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"intensity", 16, 7, 1}, {"velocity", 20, 7, 1}};
  c.height = 1;
  c.width = static_cast<std::uint32_t>(pts.size());
  c.point_step = 32;
  c.row_step = 32 * c.width;
  c.big_endian = big_endian;
  c.data.assign(c.row_step, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    put_float(c.data, 32 * i + 0, pts[i][0], big_endian);
    put_float(c.data, 32 * i + 4, pts[i][1], big_endian);
    put_float(c.data, 32 * i + 8, pts[i][2], big_endian);
    put_float(c.data, 32 * i + 16, pts[i][3], big_endian);
    put_float(c.data, 32 * i + 20, pts[i][4], big_endian);
  }
  return c;
}

TEST(PointCloud2, DecodesFieldsByNameInEitherByteOrder) {
  for (bool be : {false, true}) {
    const auto c = make_cloud({{1.5f, -0.25f, 0.125f, 21.5f, -0.75f}, {3.0f, 1.0f, 0.0f, 12.0f, 0.5f}}, be);
    RadarScan s;
    std::size_t nf = 0;
    ASSERT_EQ(decode_point_cloud(c, s, nf), "");
    ASSERT_EQ(s.detections.size(), 2u);
    EXPECT_EQ(s.detections[0].p_radar, Eigen::Vector3d(1.5, -0.25, 0.125));
    EXPECT_EQ(s.detections[0].snr_db, 21.5);
    EXPECT_EQ(s.detections[0].doppler_mps, -0.75);
    EXPECT_EQ(s.detections[1].p_radar.x(), 3.0);
    EXPECT_EQ(nf, 0u);
  }
}

TEST(PointCloud2, RejectsMalformedLayoutsWithTheReason) {
  auto expect_reject = [](rosbag_raw::Cloud c, const std::string& words) {
    RadarScan s;
    std::size_t nf = 0;
    const std::string e = decode_point_cloud(c, s, nf);
    EXPECT_NE(e.find(words), std::string::npos) << "got '" << e << "'";
    EXPECT_TRUE(s.detections.empty());
  };
  const auto good = make_cloud({{1, 2, 3, 4, 5}});
  auto c = good;
  c.fields.pop_back();  // no velocity
  expect_reject(c, "no field 'velocity'");
  c = good;
  c.fields[1].datatype = 8;  // FLOAT64
  expect_reject(c, "field 'y' is not one float32");
  c = good;
  c.fields[4].offset = 30;  // reads past the point
  expect_reject(c, "lies outside the point step");
  c = good;
  c.data.resize(20);  // cut
  expect_reject(c, "data holds 20 bytes");
  c = good;
  c.row_step = 16;
  expect_reject(c, "row_step 16 is shorter");
  c = good;
  c.error = "cannot deserialize: buffer overrun";
  expect_reject(c, "buffer overrun");
}

TEST(PointCloud2, DropsNonFinitePointsAndKeepsTheOthers) {
  const auto c = make_cloud({{1, 0, 0, 20, 0}, {NAN, 0, 0, 20, 0}, {2, 0, 0, INFINITY, 0}, {3, 0, 0, 20, 0}});
  RadarScan s;
  std::size_t nf = 0;
  ASSERT_EQ(decode_point_cloud(c, s, nf), "");
  ASSERT_EQ(s.detections.size(), 2u);
  EXPECT_EQ(s.detections[1].p_radar.x(), 3.0);
  EXPECT_EQ(nf, 2u);
}

rosbag_raw::Imu make_imu(std::int64_t bag_t, std::int64_t header_t, double az = 9.81) {
  rosbag_raw::Imu m;
  m.bag_t = bag_t;
  m.header_t = header_t;
  m.accel[2] = az;
  return m;
}

TEST(RosbagImport, PutsBothTopicsOnTheBagClockAndLosesOnlyBadMessages) {
  // GIVEN clouds with unset stamps (as ti_mmwave_rospkg writes them), one cut and one out of order, and IMU
  // samples stamped by a sensor clock 1000 s behind the bag clock, received with jitter, one holding NaN
  rosbag_raw::Contents in;
  const std::int64_t s = 1000000000LL;
  for (int k = 0; k < 6; ++k) {
    auto c = make_cloud({{1.0f + k, 0, 0, 20, 0}});
    c.bag_t = 50 * s + k * s / 10;
    c.seq = 100 + k;
    in.clouds.push_back(c);
  }
  in.clouds[2].data.resize(10);
  in.clouds[4].bag_t = in.clouds[3].bag_t - 1;
  for (int i = 0; i < 40; ++i) {
    const std::int64_t sensor_t = 40 * s + i * s / 200;
    in.imu.push_back(make_imu(sensor_t + 1000 * s + (i % 3) * 1000000, sensor_t));
  }
  in.imu[7].accel[0] = NAN;
  RosbagImportOptions o;
  o.bag = "test.bag";
  o.radar_topic = "/radar";
  o.imu_topic = "/imu";
  // WHEN the contents are imported
  RosbagImportReport rep;
  const Dataset ds = import_rosbag_contents(in, o, &rep);
  // THEN only the cut cloud, the out-of-order cloud and the NaN sample are gone, each reported
  ASSERT_EQ(ds.radar.size(), 4u);
  EXPECT_EQ(rep.radar.rejected, 1u);
  EXPECT_EQ(rep.radar.reordered, 1u);
  EXPECT_EQ(ds.radar[2].frame, 103u);
  EXPECT_EQ(ds.radar[2].t, in.clouds[3].bag_t);
  EXPECT_FALSE(rep.radar.header_stamps);
  ASSERT_EQ(ds.imu.size(), 39u);
  EXPECT_EQ(rep.imu.rejected, 1u);
  ASSERT_EQ(rep.problems.size(), 3u);
  EXPECT_NE(rep.problems[0].find("/radar message 2"), std::string::npos) << rep.problems[0];
  EXPECT_NE(rep.problems[2].find("/imu message 7"), std::string::npos) << rep.problems[2];
  // AND the IMU keeps its sensor spacing, moved onto the bag clock by the median offset (1000 s + 1 ms)
  EXPECT_TRUE(rep.imu.header_stamps);
  EXPECT_NEAR(rep.imu.header_to_bag_s, 1000.001, 1e-9);
  EXPECT_EQ(ds.imu[1].t - ds.imu[0].t, s / 200);
  EXPECT_NEAR(rep.imu.jitter_s, 0.8e-3, 0.1e-3);
  // AND the written dataset passes the strict reader
  const std::string dir = std::string(MRIO_BINARY_DIR) + "/test_rosbag_contents";
  write_dataset(dir, ds);
  EXPECT_EQ(read_dataset(dir).radar.size(), 4u);
}

rosbag_raw::Pressure make_pressure(std::int64_t bag_t, std::int64_t header_t, double pa) {
  rosbag_raw::Pressure p;
  p.bag_t = bag_t;
  p.header_t = header_t;
  p.pressure_pa = pa;
  return p;
}

TEST(RosbagImport, BarometerFollowsTheImuClockAndLosesOnlyBadSamples) {
  // GIVEN IMU samples and barometer samples stamped by one sensor clock 1000 s behind the bag, the
  // barometer received 120 ms later than the IMU (its driver's latency), two of its samples bad
  rosbag_raw::Contents in;
  const std::int64_t s = 1000000000LL;
  auto c = make_cloud({{1.0f, 0, 0, 20, 0}});
  c.bag_t = 41 * s;
  in.clouds.push_back(c);
  for (int i = 0; i < 400; ++i) {
    const std::int64_t sensor_t = 40 * s + i * s / 200;
    in.imu.push_back(make_imu(sensor_t + 1000 * s, sensor_t));
  }
  for (int i = 0; i < 50; ++i) {
    const std::int64_t sensor_t = 40 * s + 3 + i * s / 50;
    in.baro.push_back(make_pressure(sensor_t + 1000 * s + s * 12 / 100, sensor_t, 100000.0 + i));
  }
  in.baro[4].pressure_pa = NAN;
  in.baro[9].pressure_pa = 0.0;
  RosbagImportOptions o;
  o.bag = "test.bag";
  o.radar_topic = "/radar";
  o.imu_topic = "/imu";
  o.baro_topic = "/baro";
  // WHEN imported
  RosbagImportReport rep;
  const Dataset ds = import_rosbag_contents(in, o, &rep);
  // THEN the barometer keeps its sensor times, moved by the IMU's offset (one clock), less the two bad ones
  ASSERT_EQ(ds.baro.size(), 48u);
  EXPECT_EQ(rep.baro.imported, 48u);
  EXPECT_EQ(rep.baro.rejected, 2u);
  EXPECT_NEAR(rep.baro.header_to_bag_s, 1000.0, 1e-9);
  EXPECT_EQ(ds.baro[0].t, in.baro[0].header_t + 1000 * s);
  EXPECT_EQ(ds.baro[0].t - ds.imu[0].t, 3);
  EXPECT_EQ(ds.baro[4].pressure_pa, 100005.0);  // sample 4 was dropped
  ASSERT_EQ(rep.problems.size(), 2u);
  EXPECT_NE(rep.problems[0].find("/baro message 4"), std::string::npos) << rep.problems[0];
  EXPECT_NE(rep.problems[1].find("pressure 0 Pa is not finite and positive"), std::string::npos) << rep.problems[1];
  // AND a barometer stamped on another clock (here: unset stamps) takes the receive time
  for (auto& p : in.baro) p.header_t = 0;
  const Dataset other = import_rosbag_contents(in, o, &rep);
  EXPECT_FALSE(rep.baro.header_stamps);
  EXPECT_EQ(other.baro[0].t, in.baro[0].bag_t);
}

TEST(RosbagImport, StampsOnTheBagClockAlreadyAreKeptAsTheyAre) {
  // GIVEN both topics stamped by the recording host, received 0.5-3 ms later (transport latency)
  rosbag_raw::Contents in;
  const std::int64_t s = 1000000000LL;
  for (int k = 0; k < 5; ++k) {
    auto c = make_cloud({{1.0f + k, 0, 0, 20, 0}});
    c.header_t = 50 * s + k * s / 10;
    c.bag_t = c.header_t + 3000000;
    in.clouds.push_back(c);
  }
  for (int i = 0; i < 40; ++i) in.imu.push_back(make_imu(50 * s + i * s / 200 + 500000, 50 * s + i * s / 200));
  RosbagImportOptions o;
  o.bag = "test.bag";
  o.radar_topic = "/radar";
  o.imu_topic = "/imu";
  RosbagImportReport rep;
  const Dataset ds = import_rosbag_contents(in, o, &rep);
  // THEN the stamps stay as they are: moving each topic by its own latency would misalign them by 2.5 ms
  EXPECT_TRUE(rep.radar.stamps_kept && rep.imu.stamps_kept);
  EXPECT_EQ(ds.radar[3].t, in.clouds[3].header_t);
  EXPECT_EQ(ds.imu[7].t, in.imu[7].header_t);
  // AND a topic further off than the tolerance is moved, and so is the other
  for (auto& c : in.clouds) c.bag_t = c.header_t + static_cast<std::int64_t>((kSameClockTolerance_s + 0.01) * 1e9);
  const Dataset moved = import_rosbag_contents(in, o, &rep);
  EXPECT_FALSE(rep.radar.stamps_kept || rep.imu.stamps_kept);
  EXPECT_EQ(moved.radar[3].t, in.clouds[3].bag_t);
  EXPECT_EQ(moved.imu[7].t, in.imu[7].header_t + 500000);
}

TEST(RosbagImport, ReadsThePlatformCalibration) {
  const PlatformCalibration c = read_platform_calibration(kCalib);
  EXPECT_EQ(c.imu_topic, "/sensor_platform/imu");
  EXPECT_EQ(c.radar_topic, "/ti_mmwave/radar_scan_pcl");
  EXPECT_EQ(c.radar_rate_hz, 10.0);
  EXPECT_EQ(c.T_body_radar.translation(), Eigen::Vector3d(0.03, 0.03, -0.06));
  // q_b_r is written x, y, z, w and maps reve's radar axes into the body. By the source's own definition
  // (reve, ekf_rio) a ti_mmwave_rospkg point p enters those axes as (-p.y, p.x, p.z) first.
  const Eigen::Quaterniond q(-0.0746967504749, 0.923218461092, 0.375992995522, -0.0267831268675);
  const Eigen::Vector3d p(2.0, -0.5, 0.3);  // a point in our radar frame (= ti_mmwave_rospkg's)
  const Eigen::Vector3d p_body = q.normalized() * Eigen::Vector3d(-p.y(), p.x(), p.z()) + Eigen::Vector3d(0.03, 0.03, -0.06);
  EXPECT_LT((c.T_body_radar * p - p_body).norm(), 1e-12);
  // What the recording's README says of the mounting: the boresight about 45 deg right of the IMU's x axis
  // (the trigger topic is radar_right), the radar upside down.
  const Eigen::Vector3d boresight = c.T_body_radar.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(rad_to_deg(std::atan2(boresight.y(), boresight.x())), -45.0, 2.0);
  EXPECT_LT((c.T_body_radar.linear() * Eigen::Vector3d::UnitZ()).z(), -0.9);
}

TEST(RosbagImport, CalibrationErrorsNameFileAndKey) {
  const std::string path = std::string(MRIO_BINARY_DIR) + "/bad_calib.yaml";
  std::ofstream(path) << "l_b_r_x: 0.1\nl_b_r_y: abc\nl_b_r_z: 0\nq_b_r_x: 0\nq_b_r_y: 0\nq_b_r_z: 0\n";
  try {
    read_platform_calibration(path);
    FAIL() << "accepted a bad calibration";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad_calib.yaml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("l_b_r_y"), std::string::npos) << m;
    EXPECT_NE(m.find("q_b_r_w"), std::string::npos) << m;
  }
}

TEST(RosbagImport, RealRecordingImportsAndRuns) {
  if (!rosbag_support()) GTEST_SKIP() << "built without ROS bag support";
  // GIVEN the ti_mmwave_rospkg demo bag and its calibration
  RosbagImportOptions o;
  o.bag = kBag;
  o.calib = read_platform_calibration(kCalib);
  o.radar_topic = o.calib->radar_topic;
  o.imu_topic = o.calib->imu_topic;
  // WHEN it is imported
  RosbagImportReport rep;
  const Dataset ds = import_rosbag(o, &rep);
  // THEN every message of both topics is there (counts the file's README gives), with nothing dropped
  EXPECT_EQ(ds.radar.size(), 412u);
  EXPECT_EQ(ds.imu.size(), 8270u);
  EXPECT_EQ(rep.points, 17872u);
  EXPECT_TRUE(rep.problems.empty());
  std::size_t lo = 1000, hi = 0;
  for (const auto& s : ds.radar) {
    lo = std::min(lo, s.detections.size());
    hi = std::max(hi, s.detections.size());
  }
  EXPECT_EQ(lo, 19u);
  EXPECT_EQ(hi, 87u);
  // AND the radar (unset stamps) takes the bag clock, the IMU its own clock moved by ~338525 s
  EXPECT_FALSE(rep.radar.header_stamps);
  EXPECT_TRUE(rep.imu.header_stamps);
  EXPECT_NEAR(rep.imu.header_to_bag_s, 338525.0, 1.0);
  EXPECT_NEAR(ns_to_seconds(ds.radar.back().t - ds.radar.front().t), 40.1, 0.3);
  EXPECT_LT(rep.radar_to_nearest_imu_s, 2.5e-3);  // 200 Hz IMU: within half a period
  // AND a platform at rest reads about 1 g
  EXPECT_NEAR(ds.imu.front().accel.norm(), 9.81, 0.3);
  EXPECT_EQ(ds.info.rig.T_body_radar.translation(), o.calib->T_body_radar.translation());
  // AND the barometer (51 Hz, whole pascals, on the IMU's clock) is there when asked for, nothing dropped
  EXPECT_TRUE(ds.baro.empty());
  o.baro_topic = "/sensor_platform/baro";
  const Dataset with_baro = import_rosbag(o, &rep);
  ASSERT_EQ(with_baro.baro.size(), 2057u);
  EXPECT_TRUE(rep.problems.empty());
  EXPECT_EQ(rep.baro.header_to_bag_s, rep.imu.header_to_bag_s);
  EXPECT_NEAR(static_cast<double>(with_baro.baro.size() - 1) /
                  ns_to_seconds(with_baro.baro.back().t - with_baro.baro.front().t), 51.2, 0.2);
  for (const BaroSample& b : with_baro.baro) {
    ASSERT_GE(b.pressure_pa, 100146.0);
    ASSERT_LE(b.pressure_pa, 100218.0);
    ASSERT_EQ(b.pressure_pa, std::round(b.pressure_pa));
  }
  EXPECT_EQ(topics_of_type(kBag, "sensor_msgs/FluidPressure"), std::vector<std::string>{"/sensor_platform/baro"});
  // AND the pipeline runs over it with a finite pose for every scan, the barometer in the filter
  const RunResult r = run_dataset(with_baro, config_for(with_baro, "milli-rio"));
  ASSERT_EQ(r.poses.size(), ds.radar.size());
  for (const auto& p : r.poses) ASSERT_TRUE(p.T_world_body.matrix().allFinite());
  EXPECT_GT(r.stats.baro_updates, 300);
  // AND the motion check's rewind hands back the poses it ran again: streamed, they come once, each for a scan
  // already returned and changed by the second pass; offline they replace the first pass's
  ASSERT_TRUE(r.health.motion_fallback);
  OdometryPipeline pipe(config_for(with_baro, "milli-rio"));
  std::vector<PoseEstimate> first, revised;
  std::size_t i = 0, b = 0;
  for (const RadarScan& scan : with_baro.radar) {
    while (i < with_baro.imu.size() && with_baro.imu[i].t <= scan.t) pipe.feed_imu(with_baro.imu[i++]);
    while (b < with_baro.baro.size() && with_baro.baro[b].t <= scan.t) pipe.feed_baro(with_baro.baro[b++]);
    for (auto& p : pipe.feed_radar(scan)) first.push_back(p);
    for (auto& p : pipe.take_revised()) revised.push_back(p);
  }
  for (auto& p : pipe.flush()) first.push_back(p);
  EXPECT_TRUE(pipe.take_revised().empty());
  // as many as the health report says the filter went back (the hand's sway trips the check at the start of
  // the walk)
  const std::string& why = r.health.motion_fallback_reason;
  const std::size_t at = why.find("went back ");
  ASSERT_NE(at, std::string::npos) << why;
  EXPECT_NE(why.find("roll and pitch rates"), std::string::npos) << why;
  ASSERT_EQ(revised.size(), std::stoul(why.substr(at + 10)));
  for (const PoseEstimate& p : revised) {
    const auto f = std::find_if(first.begin(), first.end(), [&](const PoseEstimate& q) { return q.stamp == p.stamp; });
    ASSERT_NE(f, first.end());
    EXPECT_GT((f->T_world_body.translation() - p.T_world_body.translation()).norm(), 1e-6);
    const auto offline = std::find_if(r.poses.begin(), r.poses.end(), [&](const PoseEstimate& q) { return q.stamp == p.stamp; });
    ASSERT_NE(offline, r.poses.end());
    EXPECT_EQ(offline->T_world_body.matrix(), p.T_world_body.matrix());
  }
}

std::string import_error(const RosbagImportOptions& o);

TEST(RosbagImport, WrittenBarometerReadsBack) {
  if (!rosbag_support()) GTEST_SKIP() << "built without ROS bag support";
  rosbag_raw::Output out;
  out.radar_topic = "/radar";
  out.baro_topic = "/baro";
  const std::int64_t s = 1000000000LL;
  auto c = make_cloud({{1.0f, 0, 0, 20, 0}});
  c.bag_t = c.header_t = 10 * s;
  out.clouds.push_back(c);
  for (int i = 0; i < 20; ++i) {
    rosbag_raw::Pressure p = make_pressure(10 * s + i * s / 50 + 7, 10 * s + i * s / 50, 99000.5 + i);
    p.variance = 121.0;
    out.baro.push_back(p);
  }
  const std::string bag = std::string(MRIO_BINARY_DIR) + "/baro_roundtrip.bag";
  rosbag_raw::write(bag, out);
  const rosbag_raw::Contents back = rosbag_raw::read(bag, "/radar", "", "/baro");
  ASSERT_EQ(back.baro.size(), 20u);
  for (std::size_t i = 0; i < back.baro.size(); ++i) {
    EXPECT_EQ(back.baro[i].bag_t, out.baro[i].bag_t);
    EXPECT_EQ(back.baro[i].header_t, out.baro[i].header_t);
    EXPECT_EQ(back.baro[i].pressure_pa, out.baro[i].pressure_pa);
    EXPECT_EQ(back.baro[i].variance, 121.0);
    EXPECT_TRUE(back.baro[i].error.empty());
  }
  // A dataset's barometer goes out as FluidPressure and comes back in, sample for sample, on the same clock.
  Dataset ds;
  for (int k = 0; k < 3; ++k) {
    RadarScan scan;
    scan.t = 10 * s + k * s / 10;
    scan.frame = static_cast<std::uint64_t>(k);
    ds.radar.push_back(scan);
  }
  for (int i = 0; i < 20; ++i) ds.baro.push_back(BaroSample{10 * s + i * s / 50 + 3, 100000.25 + i});
  RosbagExportOptions eo;
  eo.bag = std::string(MRIO_BINARY_DIR) + "/baro_export.bag";
  EXPECT_EQ(export_rosbag(ds, eo).baro, 20u);
  RosbagImportOptions io;
  io.bag = eo.bag;
  io.radar_topic = eo.radar_topic;
  io.baro_topic = eo.baro_topic;
  EXPECT_EQ(import_rosbag(io).baro, ds.baro);
  // A barometer topic of another type is named.
  RosbagImportOptions o;
  o.bag = bag;
  o.radar_topic = "/radar";
  o.baro_topic = "/radar";
  EXPECT_NE(import_error(o).find("topic '/radar' is sensor_msgs/PointCloud2, expected sensor_msgs/FluidPressure"),
            std::string::npos);
}

// The message import_rosbag fails with; a test failure (and "") when it succeeds.
std::string import_error(const RosbagImportOptions& o) {
  try {
    import_rosbag(o);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << o.bag << " with radar topic " << o.radar_topic << " was accepted";
  return "";
}

TEST(RosbagImport, DamagedOrWrongBagsGiveClearErrors) {
  if (!rosbag_support()) GTEST_SKIP() << "built without ROS bag support";
  const auto bytes = read_binary_file(kBag);
  const std::string cut = std::string(MRIO_BINARY_DIR) + "/cut.bag";
  std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), 100000);
  const std::string junk = std::string(MRIO_BINARY_DIR) + "/junk.bag";
  std::ofstream(junk) << "not a bag at all\n";
  RosbagImportOptions o;
  o.radar_topic = "/ti_mmwave/radar_scan_pcl";
  for (const std::string& f : {cut, junk}) {
    o.bag = f;
    const std::string m = import_error(o);
    EXPECT_EQ(m.rfind(f + ": ", 0), 0u) << m;
  }
  o.bag = kBag;
  o.radar_topic = "/nope";
  std::string m = import_error(o);
  EXPECT_NE(m.find("no topic '/nope'; the bag has /sensor_platform/baro"), std::string::npos) << m;
  o.radar_topic = "/sensor_platform/imu";
  m = import_error(o);
  EXPECT_NE(m.find("is sensor_msgs/Imu, expected sensor_msgs/PointCloud2"), std::string::npos) << m;
}

}  // namespace
}  // namespace mrio::hw
