#include "estimator/runner.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "estimator/config_schema.hpp"
#include "estimator/detail/yaml_reader.hpp"
#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio {

PipelineConfig dataset_config(const Dataset& ds, const PipelineConfig& defaults) {
  PipelineConfig c = defaults;
  c.rig = ds.info.rig;
  const ImuNoise& n = ds.info.imu;
  if (n.gyroscope_noise_density > 0.0) c.noise.gyro_noise_density = n.gyroscope_noise_density;
  if (n.gyroscope_random_walk > 0.0) c.noise.gyro_bias_random_walk = n.gyroscope_random_walk;
  if (n.accelerometer_random_walk > 0.0) c.state.accel_bias_random_walk = n.accelerometer_random_walk;
  if (ds.baro.empty()) c.baro.enabled = false;  // no barometer: no bias state for it
  // The .cfg's Doppler bin where dataset.yaml has it; otherwise the pipeline learns it from the scans as they come
  // (a ROS bag carries no .cfg), so that a stream and its recording run alike.
  if (ds.info.radar.radial_velocity_resolution_mps > 0)
    c.doppler.ego.bin_mps = ds.info.radar.radial_velocity_resolution_mps;
  return c;
}

PipelineConfig run_base_config(const Dataset& ds, const std::string& calibration_file,
                               const std::string& config_file) {
  PipelineConfig c = dataset_config(ds);
  if (!calibration_file.empty()) c = apply_calibration(read_calibration(calibration_file), c);
  if (!config_file.empty()) c = read_pipeline_config(config_file, c);
  return c;
}

PipelineConfig config_for(const Dataset& ds, const std::string& variant) {
  return variant_config(variant, dataset_config(ds));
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
    auto it = by_time.find(p.stamp);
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

RunResult run_dataset(const Dataset& ds, const PipelineConfig& config, const EvalConfig& eval,
                      const ProgressFn& progress) {
  RunResult r;
  r.variant = config.variant;
  r.config = config;
  OdometryPipeline pipe(config);
  std::size_t i = 0, k = 0, b = 0;
  auto take = [&](std::vector<PoseEstimate>&& out) {
    // A rewind's second pass replaces the first pass's poses of those scans (the same stamps, in order).
    std::vector<PoseEstimate> revised = pipe.take_revised();
    if (!revised.empty()) {
      auto it = std::lower_bound(r.poses.begin(), r.poses.end(), revised.front().stamp,
                                 [](const PoseEstimate& p, TimeNs t) { return p.stamp < t; });
      for (PoseEstimate& p : revised) {
        while (it != r.poses.end() && it->stamp < p.stamp) ++it;
        if (it == r.poses.end() || it->stamp != p.stamp) continue;
        p.seconds = it->seconds;  // the latency is the first pass's, as a live caller had it
        *it++ = std::move(p);
      }
    }
    for (auto& p : out) r.poses.push_back(std::move(p));
  };
  // Merge by time; at equal times the IMU sample goes first, then the barometer's, then the scan.
  constexpr TimeNs kEnd = std::numeric_limits<TimeNs>::max();
  while (i < ds.imu.size() || k < ds.radar.size() || b < ds.baro.size()) {
    const TimeNs ti = i < ds.imu.size() ? ds.imu[i].t : kEnd, tk = k < ds.radar.size() ? ds.radar[k].t : kEnd,
                 tb = b < ds.baro.size() ? ds.baro[b].t : kEnd;
    if (i < ds.imu.size() && ti <= tk && ti <= tb) {
      pipe.feed_imu(ds.imu[i++]);
    } else if (b < ds.baro.size() && tb <= tk) {
      pipe.feed_baro(ds.baro[b++]);
    } else {
      take(pipe.feed_radar(ds.radar[k++]));
      if (progress) progress(k, ds.radar.size());
    }
  }
  take(pipe.flush());
  r.stats = pipe.stats();
  r.health = pipe.health();
  r.final_state = pipe.filter().state();
  r.layout = pipe.filter().layout();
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
    // Drift is taken after a first-pose alignment: the run's when it is one (origin, origin-yaw), origin
    // otherwise; the scores are reused when they already are.
    const bool first_pose = eval.alignment == Alignment::kOrigin || eval.alignment == Alignment::kOriginYaw;
    EvalResult origin_eval;
    if (!first_pose) {
      EvalConfig origin = eval;
      origin.alignment = Alignment::kOrigin;
      origin.rpe_segments_m.clear();
      origin_eval = evaluate(*ds.groundtruth, r.estimate, origin);
    }
    const EvalResult& o = first_pose ? r.eval : origin_eval;
    if (o.reference_length_m > 0.0) r.drift_pct = 100.0 * o.trans_errors_m.back() / o.reference_length_m;
  }
  return r;
}

namespace {

/// Reads every key of the schema present in the YAML on top of `base`; unknown sections and keys, ill-typed
/// values and values out of range are collected and reported together as file:line: 'section.key': what.
PipelineConfig read_pipeline_yaml(detail::YamlReader& y, const PipelineConfig& base) {
  PipelineConfig c = base;
  const YAML::Node& root = y.root();
  const std::vector<std::string> sections = pipeline_config_sections();
  y.check_keys(root, "", std::set<std::string>(sections.begin(), sections.end()));
  for (const std::string& section : sections) {
    const YAML::Node n = y.child(root, section, "", false);
    if (!n) continue;
    std::set<std::string> known;
    for (const ConfigKey& k : pipeline_config_schema())
      if (k.section == section) known.insert(k.key);
    y.check_keys(n, section, known);
    for (const ConfigKey& k : pipeline_config_schema()) {
      if (k.section != section || !detail::YamlReader::at(n, k.key)) continue;
      double value = 0.0;
      switch (k.type) {
        case ConfigType::kBool: k.ref_bool(c) = y.get_bool(n, k.key, section, k.ref_bool(c)); continue;
        case ConfigType::kString: k.ref_string(c) = y.get_string(n, k.key, section, k.ref_string(c)); continue;
        case ConfigType::kChoice: {
          const std::string name = y.get_string(n, k.key, section, k.get(c));
          std::string list;
          bool found = false;
          for (std::size_t i = 0; i < k.choices.size(); ++i) {
            list += (i == 0 ? "" : i + 1 == k.choices.size() ? " or " : ", ") + k.choices[i];
            if (k.choices[i] == name) {
              k.set_choice(c, i);
              found = true;
            }
          }
          if (!found) y.error(detail::YamlReader::at(n, k.key), k.path(), "'" + name + "' is not " + list);
          continue;
        }
        case ConfigType::kInt: {
          const long long v = y.get_int(n, k.key, section, k.ref_int(c));
          if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
            y.error(detail::YamlReader::at(n, k.key), k.path(), "out of range");
            continue;
          }
          k.ref_int(c) = static_cast<int>(v);
          value = static_cast<double>(v);
          break;
        }
        case ConfigType::kDouble:
          value = k.ref_double(c) = y.get_double(n, k.key, section, k.ref_double(c));
          break;
      }
      const bool ok = (k.min_open ? value > k.min : value >= k.min) && value <= k.max;
      if (!ok) y.error(detail::YamlReader::at(n, k.key), k.path(), k.range_text());
    }
  }
  y.finish();
  return c;
}

}  // namespace

Calibration read_calibration(const std::string& path) {
  detail::YamlReader y(path);
  y.check_keys(y.root(), "", {"T_body_radar", "radar_time_offset_s"});
  Calibration c;
  c.T_body_radar = y.get_pose(y.root(), "T_body_radar", "", true);
  c.radar_time_offset_s = y.get_double(y.root(), "radar_time_offset_s", "", 0.0, true);
  if (std::abs(c.radar_time_offset_s) > 1.0)
    y.error(y.root()["radar_time_offset_s"], "radar_time_offset_s", "must be within -1..1 s");
  y.finish();
  return c;
}

void write_calibration(const std::string& path, const Calibration& c, const std::vector<std::string>& comments) {
  std::ostringstream out;
  out.precision(17);
  for (const std::string& line : comments) out << "# " << line << "\n";
  const Eigen::Vector3d& t = c.T_body_radar.translation();
  const Eigen::Quaterniond q(c.T_body_radar.linear());
  out << "T_body_radar: {translation: [" << t.x() << ", " << t.y() << ", " << t.z() << "], rotation_xyzw: [" << q.x()
      << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]}\n"
      << "radar_time_offset_s: " << c.radar_time_offset_s << "  # radar stamp minus IMU time\n";
  std::ofstream f(path);
  if (!(f << out.str()) || !f.flush()) throw Error(path + ": cannot write");
}

Calibration calibration_of(const NavState& x) {
  Calibration c;
  c.T_body_radar = x.T_body_radar();
  c.radar_time_offset_s = x.time_offset_s;
  return c;
}

PipelineConfig apply_calibration(const Calibration& calibration, const PipelineConfig& base) {
  PipelineConfig c = base;
  c.rig.T_body_radar = calibration.T_body_radar;
  c.state.initial_time_offset_s = calibration.radar_time_offset_s;
  return c;
}

PipelineConfig read_pipeline_config(const std::string& path, const PipelineConfig& base) {
  detail::YamlReader y(path);
  return read_pipeline_yaml(y, base);
}

PipelineConfig read_pipeline_config_text(const std::string& text, const std::string& name, const PipelineConfig& base) {
  detail::YamlReader y(text, name);
  return read_pipeline_yaml(y, base);
}

std::string pipeline_config_yaml(const PipelineConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  std::string section;
  for (const ConfigKey& k : pipeline_config_schema()) {
    if (k.section != section) {
      if (!section.empty()) e << YAML::EndMap;
      section = k.section;
      e << YAML::Key << section << YAML::Value << YAML::BeginMap;
    }
    e << YAML::Key << k.key << YAML::Value << k.get(c);
  }
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace mrio
