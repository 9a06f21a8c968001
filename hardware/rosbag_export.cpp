// A dataset into a ROS1 bag (through the plain structs of rosbag_reader.hpp) and its calibration file.
#include "hardware/rosbag_export.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"
#include "estimator/time.hpp"
#include "hardware/rosbag_import.hpp"

namespace mrio::hw {

namespace {

constexpr std::uint32_t kPointStep = 32;

void put_float(std::uint8_t* p, double v) {
  const auto f = static_cast<float>(v);
  std::memcpy(p, &f, 4);  // little-endian, as the bag says (is_bigendian false) on x86-64
}

}  // namespace

std::optional<BagCloudFormat> parse_bag_cloud_format(const std::string& name) {
  if (name == "ti_mmwave") return BagCloudFormat::kTiMmwave;
  if (name == "rio") return BagCloudFormat::kRio;
  return std::nullopt;
}

rosbag_raw::Cloud encode_point_cloud(const RadarScan& scan, BagCloudFormat format) {
  rosbag_raw::Cloud c;
  c.bag_t = c.header_t = scan.t;
  c.seq = static_cast<std::uint32_t>(scan.frame);
  c.height = 1;
  c.width = static_cast<std::uint32_t>(scan.detections.size());
  c.point_step = kPointStep;
  c.row_step = c.width * kPointStep;
  const bool rio = format == BagCloudFormat::kRio;
  const std::vector<std::pair<const char*, std::uint32_t>> fields =
      rio ? std::vector<std::pair<const char*, std::uint32_t>>{{"x", 0}, {"y", 4}, {"z", 8}, {"snr_db", 16},
                                                               {"v_doppler_mps", 20}, {"noise_db", 24}, {"range", 28}}
          : std::vector<std::pair<const char*, std::uint32_t>>{{"x", 0}, {"y", 4}, {"z", 8}, {"intensity", 16},
                                                               {"velocity", 20}};
  for (const auto& [name, offset] : fields) c.fields.push_back({name, offset, kPointFieldFloat32, 1});
  c.data.assign(static_cast<std::size_t>(c.row_step), 0);
  const Eigen::Matrix3d R = R_rio_radar();
  for (std::size_t i = 0; i < scan.detections.size(); ++i) {
    const RadarDetection& d = scan.detections[i];
    std::uint8_t* p = c.data.data() + i * kPointStep;
    const Eigen::Vector3d xyz = rio ? Eigen::Vector3d(R * d.p_radar) : d.p_radar;
    put_float(p + 0, xyz.x());
    put_float(p + 4, xyz.y());
    put_float(p + 8, xyz.z());
    put_float(p + 16, d.snr_db);
    put_float(p + 20, d.doppler_mps);
    if (rio) {
      put_float(p + 24, d.noise_db);
      put_float(p + 28, d.p_radar.norm());
    }
  }
  return c;
}

std::string calibration_path_for(const std::string& bag) {
  const std::string ext = ".bag";
  if (bag.size() > ext.size() && bag.compare(bag.size() - ext.size(), ext.size(), ext) == 0)
    return bag.substr(0, bag.size() - ext.size()) + ".calib.yaml";
  return bag + ".calib.yaml";
}

std::string platform_calibration_yaml(const Dataset& ds, const RosbagExportOptions& o) {
  const Eigen::Isometry3d T_imu_radar = ds.info.rig.T_body_imu.inverse() * ds.info.rig.T_body_radar;
  // read_platform_calibration composes q_b_r with R_rio_radar; this is the inverse of that.
  const Eigen::Quaterniond q(Eigen::Matrix3d(T_imu_radar.linear() * R_rio_radar().transpose()));
  const Eigen::Vector3d& l = T_imu_radar.translation();
  std::string y = "# Written by mrio export-rosbag: the radar's pose in the IMU frame, for reve's radar axes\n"
                  "# (x right, y forward along the boresight, z up), as reve and ekf_rio read it.\n";
  y += "topic_imu: \"" + o.imu_topic + "\"\n";
  y += "topic_radar_scan: \"" + o.radar_topic + "\"\n";
  y += "# translation of the radar frame in the IMU frame [m]\n";
  y += "l_b_r_x: " + format_double(l.x()) + "\nl_b_r_y: " + format_double(l.y()) + "\nl_b_r_z: " +
       format_double(l.z()) + "\n";
  y += "# rotation radar frame to IMU frame, x y z w\n";
  y += "q_b_r_x: " + format_double(q.x()) + "\nq_b_r_y: " + format_double(q.y()) + "\nq_b_r_z: " +
       format_double(q.z()) + "\nq_b_r_w: " + format_double(q.w()) + "\n";
  if (ds.info.radar.frame_rate_hz > 0.0) y += "radar_rate: " + format_double(ds.info.radar.frame_rate_hz) + "\n";
  return y;
}

RosbagExportReport export_rosbag(const Dataset& ds, const RosbagExportOptions& o) {
  rosbag_raw::Output out;
  out.radar_topic = o.radar_topic;
  out.imu_topic = o.imu_topic;
  out.radar_frame_id = "radar";
  out.imu_frame_id = "imu";
  out.pose_frame_id = "world";
  out.twist_frame_id = "body";
  RosbagExportReport rep;
  for (const RadarScan& s : ds.radar) {
    out.clouds.push_back(encode_point_cloud(s, o.format));
    rep.points += s.detections.size();
  }
  rep.scans = ds.radar.size();
  for (const ImuSample& s : ds.imu) {
    rosbag_raw::Imu m;
    m.bag_t = m.header_t = s.t;
    for (int k = 0; k < 3; ++k) m.gyro[k] = s.gyro[k], m.accel[k] = s.accel[k];
    out.imu.push_back(m);
  }
  rep.imu = ds.imu.size();
  if (!ds.baro.empty()) {
    out.baro_topic = o.baro_topic;
    out.baro_frame_id = "baro";
    for (const BaroSample& b : ds.baro) {
      rosbag_raw::Pressure m;
      m.bag_t = m.header_t = b.t;
      m.pressure_pa = b.pressure_pa;
      out.baro.push_back(m);
    }
    rep.baro = ds.baro.size();
  }
  if (ds.groundtruth && !ds.groundtruth->empty()) {
    const Trajectory& gt = *ds.groundtruth;
    out.pose_topic = o.pose_topic;
    out.twist_topic = gt.size() >= 2 ? o.twist_topic : std::string();
    for (std::size_t i = 0; i < gt.size(); ++i) {
      rosbag_raw::Pose p;
      p.t = gt[i].t;
      for (int k = 0; k < 3; ++k) p.p[k] = gt[i].p_world[k];
      const auto& q = gt[i].q_world_body;
      p.q[0] = q.x(), p.q[1] = q.y(), p.q[2] = q.z(), p.q[3] = q.w();
      out.poses.push_back(p);
      if (gt.size() < 2) continue;
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == gt.size() ? i : i + 1;
      const double dt = ns_to_seconds(gt[b].t - gt[a].t);
      const Eigen::Matrix3d R = q.toRotationMatrix();
      const Eigen::Vector3d v_body = R.transpose() * (gt[b].p_world - gt[a].p_world) / dt;
      const Eigen::AngleAxisd dR(gt[a].q_world_body.conjugate() * gt[b].q_world_body);
      const Eigen::Vector3d w_body = dR.axis() * dR.angle() / dt;
      rosbag_raw::Twist w;
      w.t = gt[i].t;
      for (int k = 0; k < 3; ++k) w.linear[k] = v_body[k], w.angular[k] = w_body[k];
      out.twists.push_back(w);
    }
    rep.poses = gt.size();
  }
  try {
    rosbag_raw::write(o.bag, out);
  } catch (const std::runtime_error& e) {
    throw Error(o.bag + ": " + e.what());
  }
  rep.calibration = calibration_path_for(o.bag);
  write_text_file(rep.calibration, platform_calibration_yaml(ds, o));
  return rep;
}

}  // namespace mrio::hw
