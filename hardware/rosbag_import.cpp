// ROS bag contents (plain structs from rosbag_reader.cpp) into a dataset: PointCloud2 decoding, one clock
// for both topics, and a report of what was dropped and why.
#include "hardware/rosbag_import.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio::hw {

namespace {


template <class Msg>
std::vector<std::pair<TimeNs, TimeNs>> receive_stamp_pairs(const std::vector<Msg>& msgs) {
  std::vector<std::pair<TimeNs, TimeNs>> out;
  out.reserve(msgs.size());
  for (const auto& m : msgs) out.emplace_back(m.bag_t, m.header_t);
  return out;
}

/// The dataset time of each message under `rule`, and the topic's clock report.
template <class Msg>
std::vector<TimeNs> apply_clock(const std::vector<Msg>& msgs, const ClockRule& rule, TopicClock& clock) {
  clock.messages = msgs.size();
  clock.header_stamps = rule.header_stamps;
  clock.header_to_bag_s = ns_to_seconds(rule.header_to_receive);
  clock.stamps_kept = rule.kept;
  std::vector<TimeNs> t(msgs.size());
  double s = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    t[i] = rule.time(msgs[i].bag_t, msgs[i].header_t);
    const double d = ns_to_seconds(msgs[i].bag_t - t[i]);
    s += d;
    s2 += d * d;
  }
  if (!msgs.empty()) {
    const double n = static_cast<double>(msgs.size());
    clock.jitter_s = std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
  }
  return t;
}

/// Finds a float32 scalar field: its byte offset, or an error text.
std::string find_float_field(const rosbag_raw::Cloud& pc, const std::string& name, bool required,
                             std::optional<std::uint32_t>& offset) {
  for (const auto& f : pc.fields) {
    if (f.name != name) continue;
    if (f.datatype != kPointFieldFloat32 || f.count != 1)
      return "field '" + name + "' is not one float32 (datatype " + std::to_string(f.datatype) + ", count " +
             std::to_string(f.count) + ")";
    if (static_cast<std::uint64_t>(f.offset) + 4 > pc.point_step)
      return "field '" + name + "' at offset " + std::to_string(f.offset) + " lies outside the point step of " +
             std::to_string(pc.point_step) + " bytes";
    offset = f.offset;
    return {};
  }
  if (required) return "no field '" + name + "'";
  return {};
}

float read_float(const std::uint8_t* p, bool big_endian) {
  std::uint8_t b[4];
  std::memcpy(b, p, 4);
  if (big_endian) {
    std::swap(b[0], b[3]);
    std::swap(b[1], b[2]);
  }
  float v;
  std::memcpy(&v, b, 4);
  return v;
}

std::string where(const std::string& topic, std::size_t index, TimeNs bag_t) {
  return topic + " message " + std::to_string(index) + " (bag time " + format_seconds(bag_t) + " s)";
}

/// Keeps a topic's samples that are well-formed and whose time increases; counts and names the others.
struct SampleFilter {
  const std::string& topic;
  TopicClock& clock;
  std::vector<std::string>& problems;
  TimeNs last = std::numeric_limits<TimeNs>::min();
  bool take(std::size_t index, TimeNs bag_t, const std::string& problem, TimeNs t) {
    if (!problem.empty()) {
      ++clock.rejected;
      problems.push_back(where(topic, index, bag_t) + ": " + problem);
      return false;
    }
    if (t <= last) {
      ++clock.reordered;
      problems.push_back(where(topic, index, bag_t) + ": time does not increase, dropped");
      return false;
    }
    last = t;
    return true;
  }
};

}  // namespace

std::string decode_point_cloud(const rosbag_raw::Cloud& pc, RadarScan& scan, std::size_t& non_finite) {
  if (!pc.error.empty()) return pc.error;
  // Two layouts: ti_mmwave_rospkg's (velocity, intensity; our radar axes) and reve's rio layout
  // (v_doppler_mps, snr_db, noise_db; x right, y boresight, z up), told apart by the Doppler field's name.
  const bool rio = std::any_of(pc.fields.begin(), pc.fields.end(), [](const auto& f) { return f.name == "v_doppler_mps"; });
  std::optional<std::uint32_t> ox, oy, oz, ov, oi, on;
  for (auto [name, off, req] : {std::tuple{"x", &ox, true}, std::tuple{"y", &oy, true}, std::tuple{"z", &oz, true},
                                std::tuple{rio ? "v_doppler_mps" : "velocity", &ov, true},
                                std::tuple{rio ? "snr_db" : "intensity", &oi, false},
                                std::tuple{rio ? "noise_db" : "", &on, false}}) {
    if (*name == '\0') continue;
    const std::string e = find_float_field(pc, name, req, *off);
    if (!e.empty()) return e;
  }
  if (pc.height > 0 && pc.row_step < static_cast<std::uint64_t>(pc.width) * pc.point_step)
    return "row_step " + std::to_string(pc.row_step) + " is shorter than width x point_step (" +
           std::to_string(pc.width) + " x " + std::to_string(pc.point_step) + ")";
  const std::uint64_t expected = static_cast<std::uint64_t>(pc.row_step) * pc.height;
  if (expected != pc.data.size())
    return "data holds " + std::to_string(pc.data.size()) + " bytes where row_step x height says " +
           std::to_string(expected);
  std::vector<RadarDetection> out;
  // An empty cloud claiming 4e9 rows of zero points (or columns of zero rows) would loop without bound.
  if (pc.width == 0 || pc.height == 0) {
    scan.detections.clear();
    return {};
  }
  out.reserve(static_cast<std::size_t>(pc.width) * pc.height);
  const Eigen::Matrix3d R_radar_rio = R_rio_radar().transpose();
  for (std::uint32_t r = 0; r < pc.height; ++r) {
    for (std::uint32_t c = 0; c < pc.width; ++c) {
      const std::uint8_t* p =
          pc.data.data() + static_cast<std::size_t>(r) * pc.row_step + static_cast<std::size_t>(c) * pc.point_step;
      RadarDetection d;
      // ti_mmwave_rospkg publishes in the ROS convention (x forward, y left, z up): our radar frame. A rio
      // point is in reve's axes, mapped back by R_rio_radar()^T (exact: its entries are 0 and +-1).
      const Eigen::Vector3d xyz(read_float(p + *ox, pc.big_endian), read_float(p + *oy, pc.big_endian),
                                read_float(p + *oz, pc.big_endian));
      d.p_radar = rio ? Eigen::Vector3d(R_radar_rio * xyz) : xyz;
      d.doppler_mps = read_float(p + *ov, pc.big_endian);
      d.snr_db = oi ? read_float(p + *oi, pc.big_endian) : 0.0;
      d.noise_db = on ? read_float(p + *on, pc.big_endian) : 0.0;
      if (!d.p_radar.allFinite() || !std::isfinite(d.doppler_mps) || !std::isfinite(d.snr_db) ||
          !std::isfinite(d.noise_db)) {
        ++non_finite;
        continue;
      }
      out.push_back(d);
    }
  }
  scan.detections = std::move(out);
  return {};
}

ClockRule choose_clock_rule(const std::vector<std::pair<std::int64_t, std::int64_t>>& receive_stamp) {
  ClockRule rule;
  rule.header_stamps = !receive_stamp.empty() && std::all_of(receive_stamp.begin(), receive_stamp.end(),
                                                             [](const auto& m) { return m.second > 0; });
  if (!rule.header_stamps) return rule;
  std::vector<double> offsets;
  offsets.reserve(receive_stamp.size());
  for (const auto& [receive, stamp] : receive_stamp)
    if (receive > 0) offsets.push_back(static_cast<double>(receive - stamp));
  rule.header_to_receive = static_cast<TimeNs>(std::llround(median_of(offsets)));
  return rule;
}

void apply_same_clock_rule(ClockRule& radar, ClockRule& imu) {
  const auto near = [](const ClockRule& r) {
    return r.header_stamps && std::abs(ns_to_seconds(r.header_to_receive)) <= kSameClockTolerance_s;
  };
  if (!near(radar) || !near(imu)) return;
  for (ClockRule* r : {&radar, &imu}) {
    r->header_to_receive = 0;
    r->kept = true;
  }
}

DatasetInfo recording_info(const std::optional<PlatformCalibration>& calib, double radar_rate_hz,
                           double imu_rate_hz) {
  DatasetInfo info;
  info.source = "recording";
  info.radar.model = "TI mmWave (ti_mmwave_rospkg)";
  info.radar.frame_rate_hz = calib && calib->radar_rate_hz > 0.0 ? calib->radar_rate_hz : radar_rate_hz;
  if (!(info.radar.frame_rate_hz > 0.0)) info.radar.frame_rate_hz = 10.0;  // a single scan: the usual rate
  info.imu = {0.0, 0.0, 0.0, 0.0, 0.0};
  info.imu.update_rate_hz = imu_rate_hz;
  if (calib) info.rig.T_body_radar = calib->T_body_radar;  // the IMU frame is the body frame
  return info;
}

std::vector<std::string> topics_of_type(const std::string& bag, const std::string& type) {
  std::vector<std::string> out;
  try {
    for (const auto& [topic, ty] : rosbag_raw::topics(bag))
      if (ty == type) out.push_back(topic);
  } catch (const std::runtime_error& e) {
    throw Error(bag + ": " + e.what());
  }
  return out;
}

Dataset import_rosbag(const RosbagImportOptions& o, RosbagImportReport* report) {
  if (o.radar_topic.empty()) throw Error(o.bag + ": no radar topic given");
  rosbag_raw::Contents contents;
  try {
    const std::map<std::string, std::string> types = rosbag_raw::topics(o.bag);
    auto require = [&](const std::string& topic, const std::string& type) {
      auto it = types.find(topic);
      if (it == types.end()) {
        std::string known;
        for (const auto& [t, ty] : types) known += (known.empty() ? "" : ", ") + t + " (" + ty + ")";
        throw Error(o.bag + ": no topic '" + topic + "'; the bag has " + (known.empty() ? "none" : known));
      }
      if (it->second != type) throw Error(o.bag + ": topic '" + topic + "' is " + it->second + ", expected " + type);
    };
    require(o.radar_topic, "sensor_msgs/PointCloud2");
    if (!o.imu_topic.empty()) require(o.imu_topic, "sensor_msgs/Imu");
    if (!o.baro_topic.empty()) require(o.baro_topic, "sensor_msgs/FluidPressure");
    contents = rosbag_raw::read(o.bag, o.radar_topic, o.imu_topic, o.baro_topic);
  } catch (const Error&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw Error(o.bag + ": " + e.what());
  }
  return import_rosbag_contents(contents, o, report);
}

Dataset import_rosbag_contents(const rosbag_raw::Contents& in, const RosbagImportOptions& o,
                               RosbagImportReport* report) {
  RosbagImportReport rep;
  Dataset ds;
  std::size_t non_finite_points = 0;

  rep.radar.topic = o.radar_topic;
  rep.imu.topic = o.imu_topic;
  ClockRule radar_rule = choose_clock_rule(receive_stamp_pairs(in.clouds));
  ClockRule imu_rule = choose_clock_rule(receive_stamp_pairs(in.imu));
  apply_same_clock_rule(radar_rule, imu_rule);
  const std::vector<TimeNs> radar_t = apply_clock(in.clouds, radar_rule, rep.radar);
  const std::vector<TimeNs> imu_t = apply_clock(in.imu, imu_rule, rep.imu);
  TimeNs last = std::numeric_limits<TimeNs>::min();
  for (std::size_t i = 0; i < in.clouds.size(); ++i) {
    RadarScan s;
    const std::string problem = decode_point_cloud(in.clouds[i], s, non_finite_points);
    if (!problem.empty()) {
      ++rep.radar.rejected;
      rep.problems.push_back(where(o.radar_topic, i, in.clouds[i].bag_t) + ": " + problem);
      continue;
    }
    if (radar_t[i] <= last) {
      ++rep.radar.reordered;
      rep.problems.push_back(where(o.radar_topic, i, in.clouds[i].bag_t) + ": time does not increase, dropped");
      continue;
    }
    s.t = last = radar_t[i];
    // Frame numbers must increase: the header's seq where it does, the next number otherwise.
    s.frame = in.clouds[i].seq;
    if (!ds.radar.empty() && s.frame <= ds.radar.back().frame) s.frame = ds.radar.back().frame + 1;
    rep.points += s.detections.size();
    if (s.detections.empty()) ++rep.empty_scans;
    ds.radar.push_back(std::move(s));
  }
  rep.radar.imported = ds.radar.size();
  if (non_finite_points > 0)
    rep.problems.push_back(o.radar_topic + ": " + std::to_string(non_finite_points) + " non-finite points dropped");

  SampleFilter imu_keep{o.imu_topic, rep.imu, rep.problems};
  for (std::size_t i = 0; i < in.imu.size(); ++i) {
    const rosbag_raw::Imu& m = in.imu[i];
    ImuSample s;
    s.accel = Eigen::Vector3d(m.accel[0], m.accel[1], m.accel[2]);
    s.gyro = Eigen::Vector3d(m.gyro[0], m.gyro[1], m.gyro[2]);
    std::string problem = m.error;
    if (problem.empty() && (!s.accel.allFinite() || !s.gyro.allFinite()))
      problem = "non-finite acceleration or angular velocity";
    s.t = imu_t[i];
    if (imu_keep.take(i, m.bag_t, problem, s.t)) ds.imu.push_back(s);
  }
  rep.imu.imported = ds.imu.size();

  rep.baro.topic = o.baro_topic;
  ClockRule baro_rule = choose_clock_rule(receive_stamp_pairs(in.baro));
  if (baro_rule.header_stamps && imu_rule.header_stamps &&
      std::abs(ns_to_seconds(baro_rule.header_to_receive - imu_rule.header_to_receive)) < kSameSensorClockTolerance_s) {
    baro_rule = imu_rule;  // one sensor clock: the IMU's offset keeps the two in step
  }
  const std::vector<TimeNs> baro_t = apply_clock(in.baro, baro_rule, rep.baro);
  SampleFilter baro_keep{o.baro_topic, rep.baro, rep.problems};
  for (std::size_t i = 0; i < in.baro.size(); ++i) {
    const rosbag_raw::Pressure& m = in.baro[i];
    const BaroSample b{baro_t[i], m.pressure_pa};
    std::string problem = m.error;
    if (problem.empty() && !b.valid()) problem = "pressure " + format_double(m.pressure_pa) + " Pa is not finite and positive";
    if (baro_keep.take(i, m.bag_t, problem, b.t)) ds.baro.push_back(b);
  }
  rep.baro.imported = ds.baro.size();
  if (ds.radar.empty()) throw Error(o.bag + ": topic '" + o.radar_topic + "' holds no usable scan");

  // The paper pairs each scan with the IMU sample nearest by host clock: report how far that is.
  std::vector<TimeNs> scan_t, imu_times;
  for (const auto& sc : ds.radar) scan_t.push_back(sc.t);
  for (const auto& m : ds.imu) imu_times.push_back(m.t);
  rep.radar_to_nearest_imu_s = median_of(nearest_time_gaps(scan_t, imu_times));

  auto median_rate = [](const auto& v) {
    std::vector<double> dt;
    for (std::size_t i = 1; i < v.size(); ++i) dt.push_back(ns_to_seconds(v[i].t - v[i - 1].t));
    const double m = median_of(dt);
    return m > 0.0 ? 1.0 / m : 0.0;
  };
  ds.info = recording_info(o.calib, median_rate(ds.radar), median_rate(ds.imu));
  ds.info.provenance = {
      {"tool", "mrio import-rosbag 0.1.0"},
      {"source_file", o.bag},
      {"radar_topic", o.radar_topic},
      {"imu_topic", o.imu_topic},
      {"baro_topic", o.baro_topic.empty() ? "none" : o.baro_topic},
      {"time", rep.radar.stamps_kept ? "header stamps (both topics on the bag clock already)"
                                     : "bag receive time; a topic with header stamps keeps their spacing, moved by its "
                                       "median offset"}};
  if (report) *report = std::move(rep);
  return ds;
}

}  // namespace mrio::hw
