#include "estimator/runner.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "estimator/detail/yaml_reader.hpp"
#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio {

PipelineConfig config_for(const Dataset& ds, const std::string& variant, const PipelineConfig& base) {
  PipelineConfig c = variant_config(variant, base);
  c.rig = ds.info.rig;
  if (ds.info.imu.gyroscope_noise_density > 0.0) c.noise.gyro_noise_density = ds.info.imu.gyroscope_noise_density;
  if (ds.info.imu.gyroscope_random_walk > 0.0) c.noise.gyro_bias_random_walk = ds.info.imu.gyroscope_random_walk;
  return c;
}

namespace {

AssociationQuality score_association(const Dataset& ds, const std::vector<PoseEstimate>& poses) {
  AssociationQuality q;
  std::map<TimeNs, const RadarScan*> by_time;
  for (const auto& s : ds.radar) by_time[s.t] = &s;
  bool truth = false;
  std::size_t right = 0, possible = 0, ghosts = 0, frames = 0;
  const RadarScan* prev = nullptr;
  for (const auto& p : poses) {
    auto it = by_time.find(p.t);
    if (it == by_time.end()) continue;
    const RadarScan* cur = it->second;
    ++frames;
    if (prev) {
      std::map<int, std::pair<int, int>> per_surface;  // direct points before, after
      for (const auto& d : prev->detections) {
        if (d.truth && d.truth->source == SourceKind::kDirect) ++per_surface[d.truth->surface_id].first;
      }
      for (const auto& d : cur->detections) {
        if (d.truth && d.truth->source == SourceKind::kDirect) ++per_surface[d.truth->surface_id].second;
      }
      for (const auto& [s, n] : per_surface) possible += static_cast<std::size_t>(std::min(n.first, n.second));
      for (const auto& m : p.matches) {
        if (m.previous >= static_cast<int>(prev->detections.size()) ||
            m.current >= static_cast<int>(cur->detections.size()))
          continue;
        const auto& a = prev->detections[static_cast<std::size_t>(m.previous)];
        const auto& b = cur->detections[static_cast<std::size_t>(m.current)];
        ++q.matches;
        if (!a.truth || !b.truth) continue;
        truth = true;
        if (a.truth->source == SourceKind::kDirect && b.truth->source == SourceKind::kDirect &&
            a.truth->surface_id == b.truth->surface_id)
          ++right;
        if (b.truth->source != SourceKind::kDirect) ++ghosts;
      }
    }
    prev = cur;
  }
  q.has_truth = truth;
  if (q.matches) {
    q.precision = static_cast<double>(right) / static_cast<double>(q.matches);
    q.ghost_fraction = static_cast<double>(ghosts) / static_cast<double>(q.matches);
  }
  if (possible) q.recall = static_cast<double>(right) / static_cast<double>(possible);
  if (frames) q.matches_per_frame = static_cast<double>(q.matches) / static_cast<double>(frames);
  return q;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(idx));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

RunResult run_dataset(const Dataset& ds, const PipelineConfig& config, const EvalConfig& eval) {
  RunResult r;
  r.variant = config.variant;
  r.config = config;
  OdometryPipeline pipe(config);
  std::size_t i = 0, k = 0;
  auto take = [&](std::vector<PoseEstimate>&& out) {
    for (auto& p : out) r.poses.push_back(std::move(p));
  };
  // Merge by time; an IMU sample at the same time as a scan goes first.
  while (i < ds.imu.size() || k < ds.radar.size()) {
    if (k >= ds.radar.size() || (i < ds.imu.size() && ds.imu[i].t <= ds.radar[k].t)) {
      pipe.feed_imu(ds.imu[i++]);
    } else {
      take(pipe.feed_radar(ds.radar[k++]));
    }
  }
  take(pipe.flush());
  r.stats = pipe.stats();
  std::vector<double> lat;
  for (const auto& p : r.poses) {
    if (!p.T_world_body.matrix().allFinite())
      throw Error("pipeline produced a non-finite pose at t=" + format_seconds(p.t));
    r.estimate.push_back(StampedPose::from_isometry(p.t, p.T_world_body));
    lat.push_back(p.seconds * 1e3);
  }
  r.latency_p50_ms = percentile(lat, 0.5);
  r.latency_p99_ms = percentile(lat, 0.99);
  r.latency_max_ms = lat.empty() ? 0.0 : *std::max_element(lat.begin(), lat.end());
  r.association = score_association(ds, r.poses);
  if (ds.groundtruth && r.estimate.size() >= 3) {
    r.eval = evaluate(*ds.groundtruth, r.estimate, eval);
    r.evaluated = true;
    // Drift is always taken after origin alignment; reuse the scores when they already are.
    EvalResult origin_eval;
    if (eval.alignment != Alignment::kOrigin) {
      EvalConfig origin = eval;
      origin.alignment = Alignment::kOrigin;
      origin.rpe_segments_m.clear();
      origin_eval = evaluate(*ds.groundtruth, r.estimate, origin);
    }
    const EvalResult& o = eval.alignment == Alignment::kOrigin ? r.eval : origin_eval;
    if (o.reference_length_m > 0.0) r.drift_pct = 100.0 * o.trans_errors_m.back() / o.reference_length_m;
  }
  return r;
}

namespace {
PipelineConfig read_pipeline_yaml(detail::YamlReader& y, const PipelineConfig& base);
}  // namespace

PipelineConfig read_pipeline_config(const std::string& path, const PipelineConfig& base) {
  detail::YamlReader y(path);
  return read_pipeline_yaml(y, base);
}

PipelineConfig read_pipeline_config_text(const std::string& text, const std::string& name, const PipelineConfig& base) {
  detail::YamlReader y(text, name);
  return read_pipeline_yaml(y, base);
}

namespace {
/// A key that names one of a few choices: the value for the name found (or `current` when the key is
/// absent), or "'x' is not a, b or c" at the key's line.
template <typename T>
T get_choice(detail::YamlReader& y, const YAML::Node& n, const std::string& key, const std::string& path, T current,
             const std::vector<std::pair<std::string, T>>& choices) {
  std::string current_name, list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (choices[i].second == current) current_name = choices[i].first;
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i].first;
  }
  const std::string name = y.get_string(n, key, path, current_name);
  for (const auto& [k, v] : choices)
    if (k == name) return v;
  y.error(n[key], path + "." + key, "'" + name + "' is not " + list);
  return current;
}

PipelineConfig read_pipeline_yaml(detail::YamlReader& y, const PipelineConfig& base) {
  PipelineConfig c = base;
  const YAML::Node& root = y.root();
  y.check_keys(root, "", {"pipeline", "association", "matcher", "noise", "ukf", "doppler", "standstill"});
  if (YAML::Node n = y.child(root, "pipeline", "", false)) {
    const std::string p = "pipeline";
    y.check_keys(n, p,
                 {"use_association", "use_matcher", "use_doppler", "use_gravity", "imu_velocity", "learned_velocity",
                  "learned_velocity_sigma_mps", "gravity_sigma_mps2", "gravity_gate_chi2", "map_all_points",
                  "motion_model", "motion_model_file"});
    c.use_association = y.get_bool(n, "use_association", p, c.use_association);
    c.use_matcher = y.get_bool(n, "use_matcher", p, c.use_matcher);
    c.use_doppler = y.get_bool(n, "use_doppler", p, c.use_doppler);
    c.use_gravity = y.get_bool(n, "use_gravity", p, c.use_gravity);
    c.imu_velocity = y.get_bool(n, "imu_velocity", p, c.imu_velocity);
    c.learned_velocity = y.get_bool(n, "learned_velocity", p, c.learned_velocity);
    c.learned_velocity_sigma_mps = y.get_double(n, "learned_velocity_sigma_mps", p, c.learned_velocity_sigma_mps);
    if (!(c.learned_velocity_sigma_mps > 0.0))
      y.error(n["learned_velocity_sigma_mps"], p + ".learned_velocity_sigma_mps", "must be > 0");
    c.gravity_sigma_mps2 = y.get_double(n, "gravity_sigma_mps2", p, c.gravity_sigma_mps2);
    c.gravity_gate_chi2 = y.get_double(n, "gravity_gate_chi2", p, c.gravity_gate_chi2);
    c.map_all_points = y.get_bool(n, "map_all_points", p, c.map_all_points);
    c.motion_model = get_choice<std::string>(
        y, n, "motion_model", p, c.motion_model,
        {{"constant-velocity", "constant-velocity"}, {"imu-integration", "imu-integration"}, {"lstm", "lstm"}});
    c.motion_model_file = y.get_string(n, "motion_model_file", p, c.motion_model_file);
  }
  if (YAML::Node n = y.child(root, "doppler", "", false)) {
    const std::string p = "doppler";
    y.check_keys(n, p,
                 {"min_snr_db", "inlier_threshold_mps", "iterations", "min_inliers", "sigma_floor_mps",
                  "covariance_scale", "vertical_scale", "gate_chi2"});
    c.doppler.min_snr_db = y.get_double(n, "min_snr_db", p, c.doppler.min_snr_db);
    c.doppler.inlier_threshold_mps = y.get_double(n, "inlier_threshold_mps", p, c.doppler.inlier_threshold_mps);
    c.doppler.iterations = static_cast<int>(y.get_int(n, "iterations", p, c.doppler.iterations));
    c.doppler.min_inliers = static_cast<int>(y.get_int(n, "min_inliers", p, c.doppler.min_inliers));
    c.doppler.sigma_floor_mps = y.get_double(n, "sigma_floor_mps", p, c.doppler.sigma_floor_mps);
    c.doppler_covariance_scale = y.get_double(n, "covariance_scale", p, c.doppler_covariance_scale);
    c.doppler_vertical_scale = y.get_double(n, "vertical_scale", p, c.doppler_vertical_scale);
    c.doppler_gate_chi2 = y.get_double(n, "gate_chi2", p, c.doppler_gate_chi2);
  }
  if (YAML::Node n = y.child(root, "standstill", "", false)) {
    StandstillConfig& z = c.standstill;
    const std::string p = "standstill";
    y.check_keys(n, p,
                 {"enabled", "max_doppler_mps", "min_fraction", "min_points", "min_snr_db", "max_horizontal_accel_mps2",
                  "max_yaw_rate_radps", "velocity_sigma_mps", "yaw_rate_sigma_radps", "gate_chi2"});
    z.enabled = y.get_bool(n, "enabled", p, z.enabled);
    z.max_doppler_mps = y.get_double(n, "max_doppler_mps", p, z.max_doppler_mps);
    z.min_fraction = y.get_double(n, "min_fraction", p, z.min_fraction);
    z.min_points = static_cast<int>(y.get_int(n, "min_points", p, z.min_points));
    z.min_snr_db = y.get_double(n, "min_snr_db", p, z.min_snr_db);
    z.max_horizontal_accel_mps2 = y.get_double(n, "max_horizontal_accel_mps2", p, z.max_horizontal_accel_mps2);
    z.max_yaw_rate_radps = y.get_double(n, "max_yaw_rate_radps", p, z.max_yaw_rate_radps);
    z.velocity_sigma_mps = y.get_double(n, "velocity_sigma_mps", p, z.velocity_sigma_mps);
    z.yaw_rate_sigma_radps = y.get_double(n, "yaw_rate_sigma_radps", p, z.yaw_rate_sigma_radps);
    z.gate_chi2 = y.get_double(n, "gate_chi2", p, z.gate_chi2);
    const auto require = [&](bool ok, const char* key, const char* what) {
      if (!ok) y.error(n[key], p + "." + key, what);
    };
    require(z.max_doppler_mps >= 0.0, "max_doppler_mps", "must be >= 0");
    require(z.min_fraction > 0.0 && z.min_fraction <= 1.0, "min_fraction", "must be in (0, 1]");
    require(z.min_points >= 1, "min_points", "must be >= 1");
    require(z.max_horizontal_accel_mps2 >= 0.0, "max_horizontal_accel_mps2", "must be >= 0");
    require(z.max_yaw_rate_radps >= 0.0, "max_yaw_rate_radps", "must be >= 0");
    require(z.velocity_sigma_mps > 0.0, "velocity_sigma_mps", "must be > 0");
    require(z.yaw_rate_sigma_radps >= 0.0, "yaw_rate_sigma_radps", "must be >= 0");
    require(z.gate_chi2 > 0.0, "gate_chi2", "must be > 0");
  }
  if (YAML::Node n = y.child(root, "association", "", false)) {
    AssociationConfig& a = c.association;
    const std::string p = "association";
    y.check_keys(n, p,
                 {"max_value_m2", "forward_only", "forward_margin_m", "max_lateral_m2", "min_intensity_db", "d_tau",
                  "use_predicted_motion"});
    a.max_value_m2 = y.get_double(n, "max_value_m2", p, a.max_value_m2);
    a.forward_only = y.get_bool(n, "forward_only", p, a.forward_only);
    a.forward_margin_m = y.get_double(n, "forward_margin_m", p, a.forward_margin_m);
    a.max_lateral_m2 = y.get_double(n, "max_lateral_m2", p, a.max_lateral_m2);
    a.min_intensity_db = y.get_double(n, "min_intensity_db", p, a.min_intensity_db);
    a.d_tau = y.get_double(n, "d_tau", p, a.d_tau);
    a.use_predicted_motion = y.get_bool(n, "use_predicted_motion", p, a.use_predicted_motion);
  }
  if (YAML::Node n = y.child(root, "matcher", "", false)) {
    MatcherConfig& m = c.matcher;
    const std::string p = "matcher";
    m.type = get_choice(y, n, "type", p, m.type, {{"ndt", MatcherType::kNdt}, {"icp", MatcherType::kIcp}});
    y.check_keys(n, p,
                 {"type",
                  "ndt_resolution_m",
                  "ndt_step_size_m",
                  "ndt_min_points_per_cell",
                  "transformation_epsilon",
                  "max_iterations",
                  "icp_max_correspondence_m",
                  "min_points",
                  "keyframe_distance_m",
                  "keyframe_angle_deg",
                  "keyframe_interval_s",
                  "max_keyframes",
                  "map_voxel_m",
                  "min_point_sigma_m",
                  "covariance",
                  "covariance_neighbours",
                  "covariance_radius_m",
                  "point_range_sigma_m",
                  "point_azimuth_sigma_deg",
                  "point_elevation_sigma_deg"});
    m.ndt_resolution_m = y.get_double(n, "ndt_resolution_m", p, m.ndt_resolution_m);
    m.ndt_step_size_m = y.get_double(n, "ndt_step_size_m", p, m.ndt_step_size_m);
    m.ndt_min_points_per_cell = static_cast<int>(y.get_int(n, "ndt_min_points_per_cell", p, m.ndt_min_points_per_cell));
    if (m.ndt_min_points_per_cell < 3)
      y.error(n["ndt_min_points_per_cell"], p + ".ndt_min_points_per_cell",
              "must be >= 3 (a covariance needs 3 points)");
    m.transformation_epsilon = y.get_double(n, "transformation_epsilon", p, m.transformation_epsilon);
    m.max_iterations = static_cast<int>(y.get_int(n, "max_iterations", p, m.max_iterations));
    m.icp_max_correspondence_m = y.get_double(n, "icp_max_correspondence_m", p, m.icp_max_correspondence_m);
    m.min_points = static_cast<int>(y.get_int(n, "min_points", p, m.min_points));
    m.keyframe_distance_m = y.get_double(n, "keyframe_distance_m", p, m.keyframe_distance_m);
    m.keyframe_angle_deg = y.get_double(n, "keyframe_angle_deg", p, m.keyframe_angle_deg);
    m.keyframe_interval_s = y.get_double(n, "keyframe_interval_s", p, m.keyframe_interval_s);
    m.max_keyframes = static_cast<int>(y.get_int(n, "max_keyframes", p, m.max_keyframes));
    m.map_voxel_m = y.get_double(n, "map_voxel_m", p, m.map_voxel_m);
    m.min_point_sigma_m = y.get_double(n, "min_point_sigma_m", p, m.min_point_sigma_m);
    m.covariance =
        get_choice(y, n, "covariance", p, m.covariance,
                   {{"distribution", MatcherCovariance::kDistribution}, {"point", MatcherCovariance::kPointToPoint}});
    m.covariance_neighbours = static_cast<int>(y.get_int(n, "covariance_neighbours", p, m.covariance_neighbours));
    m.covariance_radius_m = y.get_double(n, "covariance_radius_m", p, m.covariance_radius_m);
    RadarPointNoise& pn = m.point_noise;
    pn.range_sigma_m = y.get_double(n, "point_range_sigma_m", p, pn.range_sigma_m);
    pn.azimuth_sigma_deg = y.get_double(n, "point_azimuth_sigma_deg", p, pn.azimuth_sigma_deg);
    pn.elevation_sigma_deg = y.get_double(n, "point_elevation_sigma_deg", p, pn.elevation_sigma_deg);
  }
  if (YAML::Node n = y.child(root, "noise", "", false)) {
    FilterNoiseConfig& f = c.noise;
    const std::string p = "noise";
    y.check_keys(n, p,
                 {"gyro_noise_density", "gyro_bias_random_walk", "acceleration_density", "imu_velocity_density",
                  "position_density", "initial_position_sigma", "initial_rotation_sigma", "initial_yaw_sigma",
                  "initial_velocity_sigma", "initial_gyro_bias_sigma", "measurement_position_floor",
                  "measurement_vertical_floor", "measurement_rotation_floor"});
    f.gyro_noise_density = y.get_double(n, "gyro_noise_density", p, f.gyro_noise_density);
    f.gyro_bias_random_walk = y.get_double(n, "gyro_bias_random_walk", p, f.gyro_bias_random_walk);
    f.acceleration_density = y.get_double(n, "acceleration_density", p, f.acceleration_density);
    f.imu_velocity_density = y.get_double(n, "imu_velocity_density", p, f.imu_velocity_density);
    f.position_density = y.get_double(n, "position_density", p, f.position_density);
    f.initial_position_sigma = y.get_double(n, "initial_position_sigma", p, f.initial_position_sigma);
    f.initial_rotation_sigma = y.get_double(n, "initial_rotation_sigma", p, f.initial_rotation_sigma);
    f.initial_yaw_sigma = y.get_double(n, "initial_yaw_sigma", p, f.initial_yaw_sigma);
    f.initial_velocity_sigma = y.get_double(n, "initial_velocity_sigma", p, f.initial_velocity_sigma);
    f.initial_gyro_bias_sigma = y.get_double(n, "initial_gyro_bias_sigma", p, f.initial_gyro_bias_sigma);
    f.measurement_position_floor = y.get_double(n, "measurement_position_floor", p, f.measurement_position_floor);
    f.measurement_vertical_floor = y.get_double(n, "measurement_vertical_floor", p, f.measurement_vertical_floor);
    f.measurement_rotation_floor = y.get_double(n, "measurement_rotation_floor", p, f.measurement_rotation_floor);
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (y.get_double(n, k, p, 0.0) < 0.0)
        y.error(kv.second, p + "." + k, "must be >= 0 (a standard deviation or density)");
    }
  }
  if (YAML::Node n = y.child(root, "ukf", "", false)) {
    const std::string p = "ukf";
    y.check_keys(n, p, {"alpha", "beta", "kappa", "gate_chi2"});
    c.ukf.alpha = y.get_double(n, "alpha", p, c.ukf.alpha);
    c.ukf.beta = y.get_double(n, "beta", p, c.ukf.beta);
    c.ukf.kappa = y.get_double(n, "kappa", p, c.ukf.kappa);
    c.ukf.gate_chi2 = y.get_double(n, "gate_chi2", p, c.ukf.gate_chi2);
  }
  y.finish();
  return c;
}
}  // namespace

std::string pipeline_config_yaml(const PipelineConfig& c) {
  YAML::Emitter e;
  auto kv = [&](const char* k, double v) { e << YAML::Key << k << YAML::Value << format_double(v); };
  auto kb = [&](const char* k, bool v) { e << YAML::Key << k << YAML::Value << (v ? "true" : "false"); };
  e << YAML::BeginMap;
  e << YAML::Key << "pipeline" << YAML::Value << YAML::BeginMap;
  kb("use_association", c.use_association);
  kb("use_matcher", c.use_matcher);
  kb("use_doppler", c.use_doppler);
  kb("use_gravity", c.use_gravity);
  kb("imu_velocity", c.imu_velocity);
  kb("learned_velocity", c.learned_velocity);
  kv("learned_velocity_sigma_mps", c.learned_velocity_sigma_mps);
  kv("gravity_sigma_mps2", c.gravity_sigma_mps2);
  kv("gravity_gate_chi2", c.gravity_gate_chi2);
  kb("map_all_points", c.map_all_points);
  e << YAML::Key << "motion_model" << YAML::Value << c.motion_model;
  if (c.motion_model == "lstm")
    e << YAML::Key << "motion_model_file" << YAML::Value
      << (c.motion_model_file.empty() ? default_motion_model_file() : c.motion_model_file);
  e << YAML::EndMap;
  e << YAML::Key << "doppler" << YAML::Value << YAML::BeginMap;
  kv("min_snr_db", c.doppler.min_snr_db);
  kv("inlier_threshold_mps", c.doppler.inlier_threshold_mps);
  e << YAML::Key << "iterations" << YAML::Value << c.doppler.iterations;
  e << YAML::Key << "min_inliers" << YAML::Value << c.doppler.min_inliers;
  kv("sigma_floor_mps", c.doppler.sigma_floor_mps);
  kv("covariance_scale", c.doppler_covariance_scale);
  kv("vertical_scale", c.doppler_vertical_scale);
  kv("gate_chi2", c.doppler_gate_chi2);
  e << YAML::EndMap;
  e << YAML::Key << "standstill" << YAML::Value << YAML::BeginMap;
  kb("enabled", c.standstill.enabled);
  kv("max_doppler_mps", c.standstill.max_doppler_mps);
  kv("min_fraction", c.standstill.min_fraction);
  e << YAML::Key << "min_points" << YAML::Value << c.standstill.min_points;
  kv("min_snr_db", c.standstill.min_snr_db);
  kv("max_horizontal_accel_mps2", c.standstill.max_horizontal_accel_mps2);
  kv("max_yaw_rate_radps", c.standstill.max_yaw_rate_radps);
  kv("velocity_sigma_mps", c.standstill.velocity_sigma_mps);
  kv("yaw_rate_sigma_radps", c.standstill.yaw_rate_sigma_radps);
  kv("gate_chi2", c.standstill.gate_chi2);
  e << YAML::EndMap;
  e << YAML::Key << "association" << YAML::Value << YAML::BeginMap;
  kv("max_value_m2", c.association.max_value_m2);
  kb("forward_only", c.association.forward_only);
  kv("forward_margin_m", c.association.forward_margin_m);
  kv("max_lateral_m2", c.association.max_lateral_m2);
  kv("min_intensity_db", c.association.min_intensity_db);
  kv("d_tau", c.association.d_tau);
  kb("use_predicted_motion", c.association.use_predicted_motion);
  e << YAML::EndMap;
  e << YAML::Key << "matcher" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "type" << YAML::Value << (c.matcher.type == MatcherType::kNdt ? "ndt" : "icp");
  kv("ndt_resolution_m", c.matcher.ndt_resolution_m);
  kv("ndt_step_size_m", c.matcher.ndt_step_size_m);
  e << YAML::Key << "ndt_min_points_per_cell" << YAML::Value << c.matcher.ndt_min_points_per_cell;
  kv("transformation_epsilon", c.matcher.transformation_epsilon);
  e << YAML::Key << "max_iterations" << YAML::Value << c.matcher.max_iterations;
  kv("icp_max_correspondence_m", c.matcher.icp_max_correspondence_m);
  e << YAML::Key << "min_points" << YAML::Value << c.matcher.min_points;
  kv("keyframe_distance_m", c.matcher.keyframe_distance_m);
  kv("keyframe_angle_deg", c.matcher.keyframe_angle_deg);
  kv("keyframe_interval_s", c.matcher.keyframe_interval_s);
  e << YAML::Key << "max_keyframes" << YAML::Value << c.matcher.max_keyframes;
  kv("map_voxel_m", c.matcher.map_voxel_m);
  kv("min_point_sigma_m", c.matcher.min_point_sigma_m);
  e << YAML::Key << "covariance" << YAML::Value
    << (c.matcher.covariance == MatcherCovariance::kDistribution ? "distribution" : "point");
  e << YAML::Key << "covariance_neighbours" << YAML::Value << c.matcher.covariance_neighbours;
  kv("covariance_radius_m", c.matcher.covariance_radius_m);
  kv("point_range_sigma_m", c.matcher.point_noise.range_sigma_m);
  kv("point_azimuth_sigma_deg", c.matcher.point_noise.azimuth_sigma_deg);
  kv("point_elevation_sigma_deg", c.matcher.point_noise.elevation_sigma_deg);
  e << YAML::EndMap;
  e << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
  kv("gyro_noise_density", c.noise.gyro_noise_density);
  kv("gyro_bias_random_walk", c.noise.gyro_bias_random_walk);
  kv("acceleration_density", c.noise.acceleration_density);
  kv("imu_velocity_density", c.noise.imu_velocity_density);
  kv("position_density", c.noise.position_density);
  kv("initial_position_sigma", c.noise.initial_position_sigma);
  kv("initial_rotation_sigma", c.noise.initial_rotation_sigma);
  kv("initial_yaw_sigma", c.noise.initial_yaw_sigma);
  kv("initial_velocity_sigma", c.noise.initial_velocity_sigma);
  kv("initial_gyro_bias_sigma", c.noise.initial_gyro_bias_sigma);
  kv("measurement_position_floor", c.noise.measurement_position_floor);
  kv("measurement_vertical_floor", c.noise.measurement_vertical_floor);
  kv("measurement_rotation_floor", c.noise.measurement_rotation_floor);
  e << YAML::EndMap;
  e << YAML::Key << "ukf" << YAML::Value << YAML::BeginMap;
  kv("alpha", c.ukf.alpha);
  kv("beta", c.ukf.beta);
  kv("kappa", c.ukf.kappa);
  kv("gate_chi2", c.ukf.gate_chi2);
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace mrio
