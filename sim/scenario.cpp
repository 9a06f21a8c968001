#include "sim/scenario.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "estimator/detail/yaml_reader.hpp"
#include "estimator/error.hpp"
#include "estimator/text_io.hpp"
#include "sim/raycaster.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"

namespace mrio::sim {

namespace fs = std::filesystem;
using detail::YamlReader;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string resolve(const fs::path& base, const std::string& p) {
  if (p.empty()) return p;
  const fs::path q(p);
  if (q.is_absolute()) return q.string();
  // The non-throwing overload: a name the OS refuses (too long, a bad component) is reported by the
  // existence check below as a missing file, not thrown as std::filesystem_error.
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(base / q, ec);
  return (ec ? (base / q).lexically_normal() : c).string();
}

Eigen::Vector3d vec3(YamlReader& y, const YAML::Node& n, const std::string& key, const std::string& path,
                     const Eigen::Vector3d& fallback) {
  auto v = y.get_vector(n, key, path, 3);
  return v ? Eigen::Vector3d(*v) : fallback;
}

// An optional seed key: a non-negative integer, 0 meaning what `zero` says.
void read_seed(YamlReader& y, const YAML::Node& n, const char* key, const std::string& p, const char* zero,
               std::uint64_t& out) {
  if (!YamlReader::at(n, key)) return;
  const long long d = y.get_int(n, key, p, 0);
  if (d < 0) y.error(YamlReader::at(n, key), p + "." + key, std::string("must be >= 0 (0: ") + zero + ")");
  out = static_cast<std::uint64_t>(d);
}

// A straight's or an arc's grade (rise per metre of path, a ramp): at most 0.3 either way (17 deg, steeper
// than any drivable ramp).
double load_grade(YamlReader& y, const YAML::Node& n, const std::string& path) {
  const double g = y.get_double(n, "grade", path, 0.0);
  if (!(std::fabs(g) <= 0.3)) y.error(YamlReader::at(n, "grade"), path + ".grade", "must be within -0.3..0.3");
  return std::isfinite(g) ? std::clamp(g, -0.3, 0.3) : 0.0;
}

void load_segments(YamlReader& y, const YAML::Node& list, MotionConfig& m) {
  if (!list.IsSequence()) {
    y.error(list, "trajectory.segments", "expected a list of motion segments");
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string path = "trajectory.segments[" + std::to_string(i) + "]";
    const std::string type = y.get_string(n, "type", path, "", true);
    MotionSegment s;
    if (type == "straight") {
      y.check_keys(n, path, {"type", "length", "speed", "grade"});
      s.type = MotionSegment::Type::kStraight;
      s.length_m = y.get_double(n, "length", path, 0.0, true);
      s.speed_mps = y.get_double(n, "speed", path, 0.0);
      s.grade = load_grade(y, n, path);
      if (s.length_m <= 0.0) y.error(YamlReader::at(n, "length"), path + ".length", "must be > 0");
    } else if (type == "arc") {
      y.check_keys(n, path, {"type", "radius", "angle_deg", "speed", "grade"});
      s.type = MotionSegment::Type::kArc;
      s.radius_m = y.get_double(n, "radius", path, 0.0, true);
      s.angle_rad = y.get_double(n, "angle_deg", path, 0.0, true) * kDeg;
      s.speed_mps = y.get_double(n, "speed", path, 0.0);
      s.grade = load_grade(y, n, path);
      if (s.radius_m <= 0.0) y.error(YamlReader::at(n, "radius"), path + ".radius", "must be > 0");
      if (s.angle_rad == 0.0) y.error(YamlReader::at(n, "angle_deg"), path + ".angle_deg", "must not be 0");
    } else if (type == "turn") {
      y.check_keys(n, path, {"type", "angle_deg", "rate_deg"});
      s.type = MotionSegment::Type::kTurn;
      s.angle_rad = y.get_double(n, "angle_deg", path, 0.0, true) * kDeg;
      s.rate_rad_s = y.get_double(n, "rate_deg", path, 0.0) * kDeg;
      if (s.angle_rad == 0.0) y.error(YamlReader::at(n, "angle_deg"), path + ".angle_deg", "must not be 0");
    } else if (type == "pause") {
      y.check_keys(n, path, {"type", "duration"});
      s.type = MotionSegment::Type::kPause;
      s.duration_s = y.get_double(n, "duration", path, 0.0, true);
      if (s.duration_s <= 0.0) y.error(YamlReader::at(n, "duration"), path + ".duration", "must be > 0");
    } else if (type == "figure_eight") {
      // Two full circles of opposite sense: the calibration loop.
      y.check_keys(n, path, {"type", "radius", "speed"});
      const double r = y.get_double(n, "radius", path, 0.0, true);
      const double v = y.get_double(n, "speed", path, 0.0);
      if (r <= 0.0) y.error(YamlReader::at(n, "radius"), path + ".radius", "must be > 0");
      MotionSegment a{MotionSegment::Type::kArc, 0.0, r, 2 * 3.14159265358979323846, 0.0, v, 0.0};
      MotionSegment b = a;
      b.angle_rad = -a.angle_rad;
      m.segments.push_back(a);
      m.segments.push_back(b);
      continue;
    } else {
      if (!type.empty())
        y.error(YamlReader::at(n, "type"), path + ".type",
                "unknown segment type '" + type + "' (straight, arc, turn, pause, figure_eight)");
      continue;
    }
    m.segments.push_back(s);
  }
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  YamlReader y(path);
  const YAML::Node& root = y.root();
  const fs::path base = fs::path(path).parent_path();
  Scenario s;
  s.file = path;
  y.check_keys(root, "",
               {"name", "description", "scene", "radar_config", "seed", "start_time", "duration", "groundtruth_rate",
                "rig", "trajectory", "imu", "baro", "radar", "phenomena", "walkers", "thresholds"});
  s.name = y.get_string(root, "name", "", "", true);
  s.description = y.get_string(root, "description", "", "");
  s.scene_file = resolve(base, y.get_string(root, "scene", "", "", true));
  s.radar_config_file = resolve(base, y.get_string(root, "radar_config", "", "", true));
  const long long seed = y.get_int(root, "seed", "", 1);
  if (seed < 0) y.error(YamlReader::at(root, "seed"), "seed", "must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  if (YAML::Node st = y.child(root, "start_time", "", false)) {
    const auto t = st.IsScalar() ? parse_seconds(st.Scalar()) : std::nullopt;
    if (!t) y.error(st, "start_time", "expected a time in seconds");
    s.start_time = t.value_or(s.start_time);
  }
  s.duration_s = y.get_double(root, "duration", "", 0.0);
  if (s.duration_s < 0.0) y.error(YamlReader::at(root, "duration"), "duration", "must be >= 0 (0: the whole motion)");
  s.groundtruth_rate_hz = y.get_double(root, "groundtruth_rate", "", s.groundtruth_rate_hz);
  if (!(s.groundtruth_rate_hz > 0.0 && s.groundtruth_rate_hz <= 10000.0))
    y.error(YamlReader::at(root, "groundtruth_rate"), "groundtruth_rate", "must be in (0, 10000] Hz");

  if (YAML::Node rig = y.child(root, "rig", "", true)) {
    y.check_keys(rig, "rig", {"T_body_radar", "T_body_imu"});
    s.rig.T_body_radar = y.get_pose(rig, "T_body_radar", "rig", true);
    s.rig.T_body_imu = y.get_pose(rig, "T_body_imu", "rig", true);
  }

  MotionConfig& m = s.motion;
  if (YAML::Node t = y.child(root, "trajectory", "", true)) {
    const std::string p = "trajectory";
    y.check_keys(t, p,
                 {"start", "start_yaw_deg", "height", "speed", "max_accel", "turn_rate_deg", "max_yaw_accel_deg",
                  "knot_interval", "rest", "segments", "vibration"});
    if (auto v = y.get_vector(t, "start", p, 2, true)) m.start_xy = *v;
    m.start_yaw_rad = y.get_double(t, "start_yaw_deg", p, 0.0) * kDeg;
    m.height_m = y.get_double(t, "height", p, m.height_m);
    m.speed_mps = y.get_double(t, "speed", p, m.speed_mps);
    m.max_accel_mps2 = y.get_double(t, "max_accel", p, m.max_accel_mps2);
    m.turn_rate_rad_s = y.get_double(t, "turn_rate_deg", p, m.turn_rate_rad_s / kDeg) * kDeg;
    m.max_yaw_accel_rad_s2 = y.get_double(t, "max_yaw_accel_deg", p, m.max_yaw_accel_rad_s2 / kDeg) * kDeg;
    m.knot_interval_s = y.get_double(t, "knot_interval", p, m.knot_interval_s);
    m.rest_s = y.get_double(t, "rest", p, m.rest_s);
    for (const char* k : {"speed", "max_accel", "turn_rate_deg", "max_yaw_accel_deg", "knot_interval"}) {
      if (YamlReader::at(t, k) && y.get_double(t, k, p, 1.0) <= 0.0) y.error(YamlReader::at(t, k), p + "." + k, "must be > 0");
    }
    if (YAML::Node segs = y.child(t, "segments", p, true)) load_segments(y, segs, m);
    if (YAML::Node v = y.child(t, "vibration", p, false)) {
      const std::string pv = p + ".vibration";
      y.check_keys(v, pv, {"roll_pitch_deg", "z", "frequency", "start", "end", "fade"});
      m.vibration.roll_pitch_amplitude_deg = y.get_double(v, "roll_pitch_deg", pv, 0.0);
      m.vibration.z_amplitude_m = y.get_double(v, "z", pv, 0.0);
      m.vibration.frequency_hz = y.get_double(v, "frequency", pv, m.vibration.frequency_hz);
      m.vibration.start_s = y.get_double(v, "start", pv, m.vibration.start_s);
      m.vibration.end_s = y.get_double(v, "end", pv, m.vibration.end_s);
      m.vibration.fade_s = y.get_double(v, "fade", pv, m.vibration.fade_s);
      if (!(m.vibration.start_s >= 0.0)) y.error(YamlReader::at(v, "start"), pv + ".start", "must be >= 0 s");
      if (!(m.vibration.fade_s > 0.0)) y.error(YamlReader::at(v, "fade"), pv + ".fade", "must be > 0 s");
      if (m.vibration.end_s > 0.0 && !(m.vibration.end_s >= m.vibration.start_s + 2.0 * m.vibration.fade_s))
        y.error(YamlReader::at(v, "end"), pv + ".end", "must be 0 (to the end) or at least start + 2 fade");
    }
  }

  ImuSimConfig& imu = s.imu;
  if (YAML::Node n = y.child(root, "imu", "", false)) {
    const std::string p = "imu";
    y.check_keys(n, p,
                 {"rate", "gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
                  "accelerometer_random_walk", "initial_gyro_bias", "initial_accel_bias", "timestamp_jitter", "gravity",
                  "noise"});
    imu.rate_hz = y.get_double(n, "rate", p, imu.rate_hz);
    imu.gyroscope_noise_density = y.get_double(n, "gyroscope_noise_density", p, imu.gyroscope_noise_density);
    imu.gyroscope_random_walk = y.get_double(n, "gyroscope_random_walk", p, imu.gyroscope_random_walk);
    imu.accelerometer_noise_density =
        y.get_double(n, "accelerometer_noise_density", p, imu.accelerometer_noise_density);
    imu.accelerometer_random_walk = y.get_double(n, "accelerometer_random_walk", p, imu.accelerometer_random_walk);
    imu.initial_gyro_bias = vec3(y, n, "initial_gyro_bias", p, imu.initial_gyro_bias);
    imu.initial_accel_bias = vec3(y, n, "initial_accel_bias", p, imu.initial_accel_bias);
    imu.timestamp_jitter_s = y.get_double(n, "timestamp_jitter", p, imu.timestamp_jitter_s);
    imu.gravity_mps2 = y.get_double(n, "gravity", p, imu.gravity_mps2);
    imu.noise = y.get_bool(n, "noise", p, imu.noise);
    if (!(imu.rate_hz > 0.0 && imu.rate_hz <= 10000.0)) y.error(YamlReader::at(n, "rate"), "imu.rate", "must be in (0, 10000] Hz");
  }

  BaroSimConfig& baro = s.baro;
  if (YAML::Node n = y.child(root, "baro", "", false)) {
    const std::string p = "baro";
    y.check_keys(n, p, {"rate", "noise", "resolution", "drift_rate", "drift_random_walk", "reference_pressure"});
    baro.enabled = true;
    baro.rate_hz = y.get_double(n, "rate", p, baro.rate_hz);
    baro.noise_m = y.get_double(n, "noise", p, baro.noise_m);
    baro.resolution_pa = y.get_double(n, "resolution", p, baro.resolution_pa);
    baro.drift_rate_mps = y.get_double(n, "drift_rate", p, baro.drift_rate_mps);
    baro.drift_random_walk = y.get_double(n, "drift_random_walk", p, baro.drift_random_walk);
    baro.reference_pa = y.get_double(n, "reference_pressure", p, baro.reference_pa);
    if (!(baro.rate_hz > 0.0 && baro.rate_hz <= 1000.0)) y.error(YamlReader::at(n, "rate"), "baro.rate", "must be in (0, 1000] Hz");
    if (!(baro.noise_m >= 0.0)) y.error(YamlReader::at(n, "noise"), "baro.noise", "must be >= 0 m");
    if (!(baro.resolution_pa >= 0.0)) y.error(YamlReader::at(n, "resolution"), "baro.resolution", "must be >= 0 Pa");
    if (!(baro.drift_random_walk >= 0.0))
      y.error(YamlReader::at(n, "drift_random_walk"), "baro.drift_random_walk", "must be >= 0 m/sqrt(s)");
    if (!(baro.reference_pa > 0.0))
      y.error(YamlReader::at(n, "reference_pressure"), "baro.reference_pressure", "must be > 0 Pa");
  }

  RadarSimConfig& r = s.radar;
  if (YAML::Node n = y.child(root, "radar", "", false)) {
    const std::string p = "radar";
    y.check_keys(n, p,
                 {"ray_step_az_deg",
                  "ray_step_el_deg",
                  "fov_az_deg",
                  "fov_el_deg",
                  "beamwidth_az_deg",
                  "beamwidth_el_deg",
                  "snr_reference_db",
                  "max_points",
                  "false_alarms_per_frame",
                  "multipath_min_specular",
                  "platform_radius",
                  "array_phase_error_deg",
                  "device_seed",
                  "noise_floor_db",
                  "stamp_jitter",
                  "time_offset",
                  "near_field_returns",
                  "near_field_min",
                  "near_field_max",
                  "near_field_snr_db",
                  "speckle",
                  "speckle_cell",
                  "false_alarm_model",
                  "array"});
    if (YamlReader::at(n, "array")) {
      try {
        r.array = board_from_name(y.get_string(n, "array", p, ""));
      } catch (const Error& e) {
        y.error(YamlReader::at(n, "array"), p + ".array", e.what());
      }
    }
    r.ray_step_az_deg = y.get_double(n, "ray_step_az_deg", p, r.ray_step_az_deg);
    r.ray_step_el_deg = y.get_double(n, "ray_step_el_deg", p, r.ray_step_el_deg);
    r.fov_az_deg = y.get_double(n, "fov_az_deg", p, r.fov_az_deg);
    r.fov_el_deg = y.get_double(n, "fov_el_deg", p, r.fov_el_deg);
    r.beamwidth_az_deg = y.get_double(n, "beamwidth_az_deg", p, r.beamwidth_az_deg);
    r.beamwidth_el_deg = y.get_double(n, "beamwidth_el_deg", p, r.beamwidth_el_deg);
    r.snr_reference_db = y.get_double(n, "snr_reference_db", p, r.snr_reference_db);
    r.max_points = static_cast<int>(y.get_int(n, "max_points", p, r.max_points));
    r.false_alarms_per_frame = y.get_double(n, "false_alarms_per_frame", p, r.false_alarms_per_frame);
    r.multipath_min_specular = y.get_double(n, "multipath_min_specular", p, r.multipath_min_specular);
    r.platform_radius_m = y.get_double(n, "platform_radius", p, r.platform_radius_m);
    r.array_phase_error_deg = y.get_double(n, "array_phase_error_deg", p, r.array_phase_error_deg);
    read_seed(y, n, "device_seed", p, "the run's seed", r.device_seed);
    r.noise_floor_db = y.get_double(n, "noise_floor_db", p, r.noise_floor_db);
    r.stamp_jitter_s = y.get_double(n, "stamp_jitter", p, r.stamp_jitter_s);
    r.time_offset_s = y.get_double(n, "time_offset", p, r.time_offset_s);
    r.near_field_returns = static_cast<int>(y.get_int(n, "near_field_returns", p, r.near_field_returns));
    r.near_field_min_m = y.get_double(n, "near_field_min", p, r.near_field_min_m);
    r.near_field_max_m = y.get_double(n, "near_field_max", p, r.near_field_max_m);
    r.near_field_snr_db = y.get_double(n, "near_field_snr_db", p, r.near_field_snr_db);
    if (YamlReader::at(n, "speckle")) {
      const std::string v = y.get_string(n, "speckle", p, "");
      if (v == "per_frame") r.speckle = Speckle::kPerFrame;
      else if (v == "geometric") r.speckle = Speckle::kGeometric;
      else y.error(YamlReader::at(n, "speckle"), p + ".speckle", "'" + v + "' is not one of per_frame, geometric");
    }
    r.speckle_cell_m = y.get_double(n, "speckle_cell", p, r.speckle_cell_m);
    if (!(r.speckle_cell_m >= 0.001 && r.speckle_cell_m <= 1.0))
      y.error(YamlReader::at(n, "speckle_cell"), p + ".speckle_cell", "must be in 0.001..1 m");
    if (YamlReader::at(n, "false_alarm_model")) {
      const std::string v = y.get_string(n, "false_alarm_model", p, "");
      if (v == "uniform") r.false_alarm_model = FalseAlarmModel::kUniform;
      else if (v == "cfar") r.false_alarm_model = FalseAlarmModel::kCfar;
      else
        y.error(YamlReader::at(n, "false_alarm_model"), p + ".false_alarm_model",
                "'" + v + "' is not one of uniform, cfar");
    }
    if (r.near_field_returns < 0 || r.near_field_returns > 100)
      y.error(YamlReader::at(n, "near_field_returns"), p + ".near_field_returns", "must be in 0..100");
    if (!(r.near_field_min_m > 0.05 && r.near_field_min_m <= r.near_field_max_m))
      y.error(YamlReader::at(n, YamlReader::at(n, "near_field_min") ? "near_field_min" : "near_field_max"),
              p + ".near_field_min", "must be over 0.05 m and at most near_field_max");
    for (const char* k :
         {"ray_step_az_deg", "ray_step_el_deg", "fov_az_deg", "fov_el_deg", "beamwidth_az_deg", "beamwidth_el_deg"}) {
      if (YamlReader::at(n, k) && y.get_double(n, k, p, 1.0) <= 0.0) y.error(YamlReader::at(n, k), p + "." + k, "must be > 0");
    }
    if (r.max_points < 1 || r.max_points > 500)
      y.error(YamlReader::at(n, "max_points"), "radar.max_points", "must be in 1..500 (the DSP's bound)");
  }
  if (YAML::Node n = y.child(root, "phenomena", "", false)) {
    y.check_keys(n, "phenomena",
                 {"multipath", "sidelobes", "false_alarms", "fluctuation", "near_field", "asymmetric_multipath"});
    r.phenomena.multipath = y.get_bool(n, "multipath", "phenomena", true);
    r.phenomena.sidelobes = y.get_bool(n, "sidelobes", "phenomena", true);
    r.phenomena.false_alarms = y.get_bool(n, "false_alarms", "phenomena", true);
    r.phenomena.fluctuation = y.get_bool(n, "fluctuation", "phenomena", true);
    r.phenomena.near_field = y.get_bool(n, "near_field", "phenomena", false);
    r.phenomena.asymmetric_multipath = y.get_bool(n, "asymmetric_multipath", "phenomena", false);
  }
  if (YAML::Node n = y.child(root, "walkers", "", false)) {
    const std::string p = "walkers";
    WalkerConfig& w = s.walkers;
    y.check_keys(n, p, {"count", "seed", "speed", "height", "radius", "reflectivity", "max_pause", "stride",
                        "leg_swing_deg"});
    w.count = static_cast<int>(y.get_int(n, "count", p, 0, true));
    if (w.count < 0 || w.count > 50) y.error(YamlReader::at(n, "count"), p + ".count", "must be in 0..50");
    read_seed(y, n, "seed", p, "from the run's seed", w.seed);
    w.speed_mps = y.get_double(n, "speed", p, w.speed_mps);
    w.height_m = y.get_double(n, "height", p, w.height_m);
    w.radius_m = y.get_double(n, "radius", p, w.radius_m);
    w.reflectivity = y.get_double(n, "reflectivity", p, w.reflectivity);
    w.max_pause_s = y.get_double(n, "max_pause", p, w.max_pause_s);
    w.stride_m = y.get_double(n, "stride", p, w.stride_m);
    w.leg_swing_rad = y.get_double(n, "leg_swing_deg", p, w.leg_swing_rad / kDeg) * kDeg;
    for (const char* k : {"speed", "height", "radius", "stride"})
      if (YamlReader::at(n, k) && !(y.get_double(n, k, p, 1.0) > 0.0)) y.error(YamlReader::at(n, k), p + "." + k, "must be > 0");
    for (const char* k : {"reflectivity", "max_pause", "leg_swing_deg"})
      if (YamlReader::at(n, k) && !(y.get_double(n, k, p, 0.0) >= 0.0)) y.error(YamlReader::at(n, k), p + "." + k, "must be >= 0");
  }
  if (YAML::Node n = y.child(root, "thresholds", "", false)) {
    const std::string p = "thresholds";
    y.check_keys(n, p, {"max_ate_trans_rmse_m", "max_ate_rot_rmse_deg", "min_association_precision"});
    AccuracyThresholds& t = s.thresholds;
    t.present = true;
    t.max_ate_trans_rmse_m = y.get_double(n, "max_ate_trans_rmse_m", p, 0.0, true);
    t.max_ate_rot_rmse_deg = y.get_double(n, "max_ate_rot_rmse_deg", p, 0.0, true);
    t.min_association_precision = y.get_double(n, "min_association_precision", p, 0.0, true);
  }
  y.finish();
  // Referenced files are checked last so that their own errors name their own file and line.
  for (const auto& f : {s.scene_file, s.radar_config_file}) {
    std::error_code ec;
    if (!fs::exists(f, ec)) throw ParseError(path, 0, "referenced file '" + f + "' does not exist");
  }
  try {
    MotionTrajectory probe(s.motion);
  } catch (const Error& e) {
    throw ParseError(path, YamlReader::line_of(YamlReader::at(root, "trajectory")), std::string("trajectory: ") + e.what());
  }
  return s;
}

std::string resolved_yaml(const Scenario& s) {
  YAML::Emitter e;
  auto num = [](double v) { return format_double(v); };
  auto seq3 = [&](const Eigen::Vector3d& v) {
    e << YAML::Flow << YAML::BeginSeq << num(v.x()) << num(v.y()) << num(v.z()) << YAML::EndSeq;
  };
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "description" << YAML::Value << s.description;
  e << YAML::Key << "scene" << YAML::Value << s.scene_file;
  e << YAML::Key << "radar_config" << YAML::Value << s.radar_config_file;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  e << YAML::Key << "start_time" << YAML::Value << format_seconds(s.start_time);
  e << YAML::Key << "duration" << YAML::Value << num(s.duration_s);
  e << YAML::Key << "groundtruth_rate" << YAML::Value << num(s.groundtruth_rate_hz);
  e << YAML::Key << "rig" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "T_body_radar" << YAML::Value;
  detail::emit_pose(e, s.rig.T_body_radar);
  e << YAML::Key << "T_body_imu" << YAML::Value;
  detail::emit_pose(e, s.rig.T_body_imu);
  e << YAML::EndMap;
  const MotionConfig& m = s.motion;
  e << YAML::Key << "trajectory" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginSeq << num(m.start_xy.x()) << num(m.start_xy.y())
    << YAML::EndSeq;
  e << YAML::Key << "start_yaw_deg" << YAML::Value << num(m.start_yaw_rad / kDeg);
  e << YAML::Key << "height" << YAML::Value << num(m.height_m);
  e << YAML::Key << "speed" << YAML::Value << num(m.speed_mps);
  e << YAML::Key << "max_accel" << YAML::Value << num(m.max_accel_mps2);
  e << YAML::Key << "turn_rate_deg" << YAML::Value << num(m.turn_rate_rad_s / kDeg);
  e << YAML::Key << "max_yaw_accel_deg" << YAML::Value << num(m.max_yaw_accel_rad_s2 / kDeg);
  e << YAML::Key << "knot_interval" << YAML::Value << num(m.knot_interval_s);
  e << YAML::Key << "rest" << YAML::Value << num(m.rest_s);
  e << YAML::Key << "segments" << YAML::Value << YAML::BeginSeq;
  for (const auto& g : m.segments) {
    e << YAML::Flow << YAML::BeginMap;
    switch (g.type) {
      case MotionSegment::Type::kStraight:
        e << YAML::Key << "type" << YAML::Value << "straight" << YAML::Key << "length" << YAML::Value
          << num(g.length_m);
        if (g.speed_mps > 0) e << YAML::Key << "speed" << YAML::Value << num(g.speed_mps);
        if (g.grade != 0) e << YAML::Key << "grade" << YAML::Value << num(g.grade);
        break;
      case MotionSegment::Type::kArc:
        e << YAML::Key << "type" << YAML::Value << "arc" << YAML::Key << "radius" << YAML::Value << num(g.radius_m)
          << YAML::Key << "angle_deg" << YAML::Value << num(g.angle_rad / kDeg);
        if (g.speed_mps > 0) e << YAML::Key << "speed" << YAML::Value << num(g.speed_mps);
        if (g.grade != 0) e << YAML::Key << "grade" << YAML::Value << num(g.grade);
        break;
      case MotionSegment::Type::kTurn:
        e << YAML::Key << "type" << YAML::Value << "turn" << YAML::Key << "angle_deg" << YAML::Value
          << num(g.angle_rad / kDeg);
        if (g.rate_rad_s > 0) e << YAML::Key << "rate_deg" << YAML::Value << num(g.rate_rad_s / kDeg);
        break;
      case MotionSegment::Type::kPause:
        e << YAML::Key << "type" << YAML::Value << "pause" << YAML::Key << "duration" << YAML::Value
          << num(g.duration_s);
        break;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "vibration" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "roll_pitch_deg" << YAML::Value << num(m.vibration.roll_pitch_amplitude_deg);
  e << YAML::Key << "z" << YAML::Value << num(m.vibration.z_amplitude_m);
  e << YAML::Key << "frequency" << YAML::Value << num(m.vibration.frequency_hz);
  e << YAML::Key << "start" << YAML::Value << num(m.vibration.start_s);
  e << YAML::Key << "end" << YAML::Value << num(m.vibration.end_s);
  e << YAML::Key << "fade" << YAML::Value << num(m.vibration.fade_s);
  e << YAML::EndMap << YAML::EndMap;
  const ImuSimConfig& i = s.imu;
  e << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rate" << YAML::Value << num(i.rate_hz);
  e << YAML::Key << "gyroscope_noise_density" << YAML::Value << num(i.gyroscope_noise_density);
  e << YAML::Key << "gyroscope_random_walk" << YAML::Value << num(i.gyroscope_random_walk);
  e << YAML::Key << "accelerometer_noise_density" << YAML::Value << num(i.accelerometer_noise_density);
  e << YAML::Key << "accelerometer_random_walk" << YAML::Value << num(i.accelerometer_random_walk);
  e << YAML::Key << "initial_gyro_bias" << YAML::Value;
  seq3(i.initial_gyro_bias);
  e << YAML::Key << "initial_accel_bias" << YAML::Value;
  seq3(i.initial_accel_bias);
  e << YAML::Key << "timestamp_jitter" << YAML::Value << num(i.timestamp_jitter_s);
  e << YAML::Key << "gravity" << YAML::Value << num(i.gravity_mps2);
  e << YAML::Key << "noise" << YAML::Value << (i.noise ? "true" : "false");
  e << YAML::EndMap;
  if (s.baro.enabled) {
    const BaroSimConfig& b = s.baro;
    e << YAML::Key << "baro" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "rate" << YAML::Value << num(b.rate_hz);
    e << YAML::Key << "noise" << YAML::Value << num(b.noise_m);
    e << YAML::Key << "resolution" << YAML::Value << num(b.resolution_pa);
    e << YAML::Key << "drift_rate" << YAML::Value << num(b.drift_rate_mps);
    e << YAML::Key << "drift_random_walk" << YAML::Value << num(b.drift_random_walk);
    e << YAML::Key << "reference_pressure" << YAML::Value << num(b.reference_pa);
    e << YAML::EndMap;
  }
  const RadarSimConfig& r = s.radar;
  e << YAML::Key << "radar" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "array" << YAML::Value << std::string(board_name(r.array));
  e << YAML::Key << "ray_step_az_deg" << YAML::Value << num(r.ray_step_az_deg);
  e << YAML::Key << "ray_step_el_deg" << YAML::Value << num(r.ray_step_el_deg);
  e << YAML::Key << "fov_az_deg" << YAML::Value << num(r.fov_az_deg);
  e << YAML::Key << "fov_el_deg" << YAML::Value << num(r.fov_el_deg);
  e << YAML::Key << "beamwidth_az_deg" << YAML::Value << num(r.beamwidth_az_deg);
  e << YAML::Key << "beamwidth_el_deg" << YAML::Value << num(r.beamwidth_el_deg);
  e << YAML::Key << "snr_reference_db" << YAML::Value << num(r.snr_reference_db);
  e << YAML::Key << "max_points" << YAML::Value << r.max_points;
  e << YAML::Key << "false_alarms_per_frame" << YAML::Value << num(r.false_alarms_per_frame);
  e << YAML::Key << "multipath_min_specular" << YAML::Value << num(r.multipath_min_specular);
  e << YAML::Key << "platform_radius" << YAML::Value << num(r.platform_radius_m);
  e << YAML::Key << "array_phase_error_deg" << YAML::Value << num(r.array_phase_error_deg);
  e << YAML::Key << "device_seed" << YAML::Value << r.device_seed;
  e << YAML::Key << "noise_floor_db" << YAML::Value << num(r.noise_floor_db);
  e << YAML::Key << "stamp_jitter" << YAML::Value << num(r.stamp_jitter_s);
  e << YAML::Key << "time_offset" << YAML::Value << num(r.time_offset_s);
  e << YAML::Key << "near_field_returns" << YAML::Value << r.near_field_returns;
  e << YAML::Key << "near_field_min" << YAML::Value << num(r.near_field_min_m);
  e << YAML::Key << "near_field_max" << YAML::Value << num(r.near_field_max_m);
  e << YAML::Key << "near_field_snr_db" << YAML::Value << num(r.near_field_snr_db);
  e << YAML::Key << "speckle" << YAML::Value << (r.speckle == Speckle::kGeometric ? "geometric" : "per_frame");
  e << YAML::Key << "speckle_cell" << YAML::Value << num(r.speckle_cell_m);
  e << YAML::Key << "false_alarm_model" << YAML::Value
    << (r.false_alarm_model == FalseAlarmModel::kCfar ? "cfar" : "uniform");
  e << YAML::EndMap;
  e << YAML::Key << "phenomena" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "multipath" << YAML::Value << (r.phenomena.multipath ? "true" : "false");
  e << YAML::Key << "sidelobes" << YAML::Value << (r.phenomena.sidelobes ? "true" : "false");
  e << YAML::Key << "false_alarms" << YAML::Value << (r.phenomena.false_alarms ? "true" : "false");
  e << YAML::Key << "fluctuation" << YAML::Value << (r.phenomena.fluctuation ? "true" : "false");
  e << YAML::Key << "near_field" << YAML::Value << (r.phenomena.near_field ? "true" : "false");
  e << YAML::Key << "asymmetric_multipath" << YAML::Value << (r.phenomena.asymmetric_multipath ? "true" : "false");
  e << YAML::EndMap;
  if (s.walkers.count > 0) {
    const WalkerConfig& w = s.walkers;
    e << YAML::Key << "walkers" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "count" << YAML::Value << w.count;
    e << YAML::Key << "seed" << YAML::Value << w.seed;
    e << YAML::Key << "speed" << YAML::Value << num(w.speed_mps);
    e << YAML::Key << "height" << YAML::Value << num(w.height_m);
    e << YAML::Key << "radius" << YAML::Value << num(w.radius_m);
    e << YAML::Key << "reflectivity" << YAML::Value << num(w.reflectivity);
    e << YAML::Key << "max_pause" << YAML::Value << num(w.max_pause_s);
    e << YAML::Key << "stride" << YAML::Value << num(w.stride_m);
    e << YAML::Key << "leg_swing_deg" << YAML::Value << num(w.leg_swing_rad / kDeg);
    e << YAML::EndMap;
  }
  if (s.thresholds.present) {
    e << YAML::Key << "thresholds" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "max_ate_trans_rmse_m" << YAML::Value << num(s.thresholds.max_ate_trans_rmse_m);
    e << YAML::Key << "max_ate_rot_rmse_deg" << YAML::Value << num(s.thresholds.max_ate_rot_rmse_deg);
    e << YAML::Key << "min_association_precision" << YAML::Value << num(s.thresholds.min_association_precision);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

SimulationResult simulate(const Scenario& s, int threads, std::uint64_t seed_override, const ProgressFn& progress) {
  const std::uint64_t seed = seed_override ? seed_override : s.seed;
  SimulationResult result;
  result.scene = load_scene(s.scene_file);
  const Scene& scene = result.scene;
  const RadarConfig cfg = read_radar_cfg(s.radar_config_file);
  const RayCaster caster(scene);
  const RadarSimulator radar(scene, caster, cfg, s.radar, seed);
  const MotionTrajectory motion(s.motion);
  const double duration = s.duration_s > 0.0 ? std::min(s.duration_s, motion.duration_s()) : motion.duration_s();
  const WalkerPaths walkers(scene, caster, s.walkers, duration, s.walkers.seed ? s.walkers.seed : derive_seed(seed, 77));

  result.rays_per_frame = radar.rays_per_frame();
  result.noise_candidates_per_frame = radar.noise_candidates_per_frame();
  Dataset& ds = result.dataset;
  ds.info.source = "simulation";
  ds.info.rig = s.rig;
  ds.info.radar = summarize(cfg, s.radar.array == ArrayBoard::kIwr6843Aop ? "IWR6843AOP" : "AWR1843");
  ds.info.imu = s.imu.noise_summary();
  ds.info.provenance = {{"tool", "mrio simulate 0.1.0"},
                        {"scenario", s.name},
                        {"scenario_file", s.file},
                        {"scene", scene.name},
                        {"seed", std::to_string(seed)}};

  std::vector<ImuSample> imu = simulate_imu(motion, s.rig.T_body_imu, s.imu, seed, s.start_time);
  while (!imu.empty() && ns_to_seconds(imu.back().t - s.start_time) > duration + 1e-9) imu.pop_back();
  ds.imu = std::move(imu);
  if (s.baro.enabled) {
    ds.baro = simulate_baro(motion, s.baro, seed, s.start_time);
    while (!ds.baro.empty() && ns_to_seconds(ds.baro.back().t - s.start_time) > duration + 1e-9) ds.baro.pop_back();
  }

  const double frame_period = 1.0 / derive(cfg).frame_rate_hz;
  const int n_frames = static_cast<int>(std::floor(duration / frame_period + 1e-9)) + 1;
  result.frames.resize(static_cast<std::size_t>(n_frames));
  result.walker_paths.assign(walkers.size(), std::vector<Eigen::Vector2d>(static_cast<std::size_t>(n_frames)));
  const Eigen::Isometry3d& T_br = s.rig.T_body_radar;
  auto render = [&](int k) {
    const double t = k * frame_period;
    const MotionState st = motion.state(t);
    const Eigen::Isometry3d T_wr = st.T_world_body * T_br;
    // Velocity of the radar's origin: body velocity plus the lever-arm term omega x r.
    const Eigen::Vector3d v_world = st.v_world + st.T_world_body.linear() * st.omega_body.cross(T_br.translation());
    const Eigen::Vector3d v_radar = T_wr.linear().transpose() * v_world;
    Rng jitter(derive_seed(seed, 5000 + static_cast<std::uint64_t>(k)));
    const TimeNs stamp =
        s.start_time + seconds_to_ns(t + s.radar.time_offset_s + jitter.normal(s.radar.stamp_jitter_s));
    const std::vector<WalkerPose> people = walkers.at(t);
    for (std::size_t w = 0; w < people.size(); ++w)
      result.walker_paths[w][static_cast<std::size_t>(k)] = people[w].feet.head<2>();
    result.frames[static_cast<std::size_t>(k)] = radar.simulate(stamp, static_cast<std::uint64_t>(k + 1), T_wr, v_radar,
                                                                static_cast<std::uint64_t>(k), nullptr, &people);
  };
  const auto t0 = std::chrono::steady_clock::now();
  threads = std::max(1, std::min(threads, n_frames));
  std::atomic<std::size_t> rendered{0};
  auto render_and_report = [&](int k) {
    render(k);
    const std::size_t n = ++rendered;
    if (progress) progress(n, static_cast<std::size_t>(n_frames));
  };
  if (threads == 1) {
    for (int k = 0; k < n_frames; ++k) render_and_report(k);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < threads; ++w) {
      pool.emplace_back([&, w] {
        for (int k = w; k < n_frames; k += threads) render_and_report(k);
      });
    }
    for (auto& th : pool) th.join();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (std::size_t k = 0; k < result.frames.size(); ++k) {
    if (k > 0 && result.frames[k].scan.t <= result.frames[k - 1].scan.t)
      result.frames[k].scan.t = result.frames[k - 1].scan.t + 1;
    ds.radar.push_back(result.frames[k].scan);
  }

  Trajectory gt;
  const int n_gt = static_cast<int>(std::floor(duration * s.groundtruth_rate_hz + 1e-9)) + 1;
  for (int i = 0; i < n_gt; ++i) {
    const double t = i / s.groundtruth_rate_hz;
    gt.push_back(StampedPose::from_isometry(s.start_time + seconds_to_ns(t), motion.state(t).T_world_body));
  }
  ds.groundtruth = std::move(gt);
  return result;
}

}  // namespace mrio::sim
