#include "estimator/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <vector>

#include "estimator/detail/yaml_reader.hpp"
#include "estimator/doppler.hpp"
#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio {

const char* const kImuCsvHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]";

const char* const kBaroCsvHeader = "t_ns,pressure_pa";

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kRadarColumns = {"t_ns", "frame", "x", "y", "z", "doppler", "snr_db", "noise_db"};
const std::vector<std::string> kRadarTruthColumns = {"source", "surface"};
const std::vector<std::string> kFrameColumns = {"t_ns", "frame", "num_detections"};

// Checks a CSV header against the expected column names and says which column is missing or wrong.
void check_header(LineReader& r, std::string_view line, const std::vector<std::string>& expected) {
  std::string_view body = line;
  if (!body.empty() && body.front() == '#') body.remove_prefix(1);
  const auto f = split(body, ',');
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (i >= f.size()) r.fail("header is missing column '" + expected[i] + "' (column " + std::to_string(i + 1) + ")");
    if (trim(f[i]) != expected[i]) {
      r.fail("header column " + std::to_string(i + 1) + " is '" + std::string(trim(f[i])) + "', expected '" +
             expected[i] + "'");
    }
  }
  if (f.size() > expected.size())
    r.fail("header has unexpected extra column '" + std::string(trim(f[expected.size()])) + "'");
}

std::vector<std::string> imu_columns() {
  std::vector<std::string> cols;
  for (auto c : split(std::string_view(kImuCsvHeader + 1), ',')) cols.emplace_back(c);
  return cols;
}

std::vector<std::string_view> fields_of(LineReader& r, std::string_view line, std::size_t n) {
  auto f = split(line, ',');
  if (f.size() != n) {
    r.fail("expected " + std::to_string(n) + " comma-separated fields, found " + std::to_string(f.size()));
  }
  return f;
}

std::vector<ImuSample> read_imu_csv(const std::string& path) {
  LineReader r(path);
  std::string line;
  if (!r.next(line)) r.fail("empty file: expected the header row '" + std::string(kImuCsvHeader) + "'");
  const auto cols = imu_columns();
  check_header(r, line, cols);
  std::vector<ImuSample> out;
  while (r.next(line)) {
    if (trim(line).empty()) continue;
    const auto f = fields_of(r, line, cols.size());
    ImuSample s;
    s.t = r.parse_int(f[0], cols[0]);
    for (int i = 0; i < 3; ++i) s.gyro[i] = r.parse_double(f[1 + i], cols[1 + i]);
    for (int i = 0; i < 3; ++i) s.accel[i] = r.parse_double(f[4 + i], cols[4 + i]);
    if (!out.empty() && s.t <= out.back().t) {
      r.fail("time " + std::to_string(s.t) + " ns is not after the previous sample's " + std::to_string(out.back().t) +
             " ns (time must increase)");
    }
    out.push_back(s);
  }
  return out;
}

std::vector<BaroSample> read_baro_csv(const std::string& path) {
  LineReader r(path);
  std::string line;
  if (!r.next(line)) r.fail("empty file: expected the header row '" + std::string(kBaroCsvHeader) + "'");
  check_header(r, line, {"t_ns", "pressure_pa"});
  std::vector<BaroSample> out;
  while (r.next(line)) {
    if (trim(line).empty()) continue;
    const auto f = fields_of(r, line, 2);
    BaroSample s;
    s.t = r.parse_int(f[0], "t_ns");
    s.pressure_pa = r.parse_double(f[1], "pressure_pa");
    if (!(s.pressure_pa > 0.0)) r.fail("column 'pressure_pa': " + std::string(trim(f[1])) + " Pa is not positive");
    if (!out.empty() && s.t <= out.back().t) {
      r.fail("time " + std::to_string(s.t) + " ns is not after the previous sample's " + std::to_string(out.back().t) +
             " ns (time must increase)");
    }
    out.push_back(s);
  }
  return out;
}

struct FrameRow {
  RadarScan scan;
  std::size_t expected = 0;
  std::int64_t line = 0;
};

std::vector<FrameRow> read_frames_csv(const std::string& path) {
  LineReader r(path);
  std::string line;
  if (!r.next(line)) r.fail("empty file: expected the header row 't_ns,frame,num_detections'");
  check_header(r, line, kFrameColumns);
  std::vector<FrameRow> out;
  while (r.next(line)) {
    if (trim(line).empty()) continue;
    const auto f = fields_of(r, line, kFrameColumns.size());
    FrameRow row;
    row.line = r.line_number();
    row.scan.t = r.parse_int(f[0], "t_ns");
    const std::int64_t frame = r.parse_int(f[1], "frame");
    const std::int64_t n = r.parse_int(f[2], "num_detections");
    if (frame < 0) r.fail("column 'frame': negative frame number " + std::to_string(frame));
    if (n < 0) r.fail("column 'num_detections': negative count " + std::to_string(n));
    row.scan.frame = static_cast<std::uint64_t>(frame);
    row.expected = static_cast<std::size_t>(n);
    if (!out.empty()) {
      if (row.scan.t <= out.back().scan.t) {
        r.fail("time " + std::to_string(row.scan.t) + " ns is not after the previous frame's " +
               std::to_string(out.back().scan.t) + " ns (time must increase)");
      }
      if (row.scan.frame <= out.back().scan.frame) {
        r.fail("frame number " + std::to_string(row.scan.frame) + " is not after the previous " +
               std::to_string(out.back().scan.frame));
      }
    }
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<RadarScan> read_radar(const std::string& frames_path, const std::string& radar_path) {
  std::vector<FrameRow> frames = read_frames_csv(frames_path);
  LineReader r(radar_path);
  std::string line;
  if (!r.next(line)) r.fail("empty file: expected the header row");
  const bool has_truth = split(line, ',').size() > kRadarColumns.size();
  std::vector<std::string> cols = kRadarColumns;
  if (has_truth) cols.insert(cols.end(), kRadarTruthColumns.begin(), kRadarTruthColumns.end());
  check_header(r, line, cols);

  std::size_t cur = 0;  // index into frames of the scan the rows are filling
  auto skip_complete = [&]() {
    while (cur < frames.size() && frames[cur].scan.detections.size() == frames[cur].expected) ++cur;
  };
  skip_complete();
  while (r.next(line)) {
    if (trim(line).empty()) continue;
    const auto f = fields_of(r, line, cols.size());
    const TimeNs t = r.parse_int(f[0], "t_ns");
    const std::int64_t frame = r.parse_int(f[1], "frame");
    if (cur >= frames.size()) {
      r.fail("detection of frame " + std::to_string(frame) + " beyond the detections that radar_frames.csv lists");
    }
    FrameRow& fr = frames[cur];
    if (frame < 0 || static_cast<std::uint64_t>(frame) != fr.scan.frame) {
      r.fail("frame " + std::to_string(frame) + " out of order: expected a detection of frame " +
             std::to_string(fr.scan.frame) + " (" + std::to_string(fr.expected - fr.scan.detections.size()) +
             " more, per " + frames_path + ":" + std::to_string(fr.line) + ")");
    }
    if (t != fr.scan.t) {
      r.fail("time " + std::to_string(t) + " ns of frame " + std::to_string(frame) + " differs from " +
             std::to_string(fr.scan.t) + " ns in " + frames_path + ":" + std::to_string(fr.line));
    }
    RadarDetection d;
    for (int i = 0; i < 3; ++i) d.p_radar[i] = r.parse_double(f[2 + i], cols[2 + i]);
    d.doppler_mps = r.parse_double(f[5], "doppler");
    d.snr_db = r.parse_double(f[6], "snr_db");
    d.noise_db = r.parse_double(f[7], "noise_db");
    if (has_truth) {
      DetectionTruth truth;
      const auto kind = parse_source_kind(trim(f[8]));
      if (!kind) {
        r.fail("column 'source': '" + std::string(trim(f[8])) +
               "' is not one of direct, multipath, sidelobe, noise, near_field, actor");
      }
      truth.source = *kind;
      const std::int64_t surface = r.parse_int(f[9], "surface");
      if (surface < -1 || surface > INT32_MAX)
        r.fail("column 'surface': id " + std::to_string(surface) + " out of range");
      truth.surface_id = static_cast<std::int32_t>(surface);
      d.truth = truth;
    }
    fr.scan.detections.push_back(std::move(d));
    skip_complete();
  }
  if (cur < frames.size()) {
    const FrameRow& fr = frames[cur];
    r.fail("end of file: frame " + std::to_string(fr.scan.frame) + " has " + std::to_string(fr.scan.detections.size()) +
           " detections, " + frames_path + ":" + std::to_string(fr.line) + " says " + std::to_string(fr.expected));
  }
  std::vector<RadarScan> scans;
  scans.reserve(frames.size());
  for (auto& fr : frames) scans.push_back(std::move(fr.scan));
  return scans;
}

void require_file(const fs::path& p) {
  if (!fs::exists(p)) throw ParseError(p.string(), 0, "missing: a dataset folder needs this file");
}

std::string dataset_yaml(const DatasetInfo& info) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format_version" << YAML::Value << info.format_version;
  y << YAML::Key << "source" << YAML::Value << info.source;
  y << YAML::Key << "rig" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "T_body_radar" << YAML::Value;
  detail::emit_pose(y, info.rig.T_body_radar);
  y << YAML::Key << "T_body_imu" << YAML::Value;
  detail::emit_pose(y, info.rig.T_body_imu);
  y << YAML::EndMap;
  const RadarSummary& r = info.radar;
  y << YAML::Key << "radar" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "model" << YAML::Value << r.model;
  y << YAML::Key << "config" << YAML::Value << r.config;
  y << YAML::Key << "frame_rate_hz" << YAML::Value << format_double(r.frame_rate_hz);
  y << YAML::Key << "range_resolution_m" << YAML::Value << format_double(r.range_resolution_m);
  y << YAML::Key << "max_range_m" << YAML::Value << format_double(r.max_range_m);
  y << YAML::Key << "radial_velocity_resolution_mps" << YAML::Value << format_double(r.radial_velocity_resolution_mps);
  y << YAML::Key << "max_radial_velocity_mps" << YAML::Value << format_double(r.max_radial_velocity_mps);
  y << YAML::Key << "azimuth_fov_deg" << YAML::Value << format_double(r.azimuth_fov_deg);
  y << YAML::Key << "elevation_fov_deg" << YAML::Value << format_double(r.elevation_fov_deg);
  y << YAML::EndMap;
  const ImuNoise& n = info.imu;
  y << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "update_rate" << YAML::Value << format_double(n.update_rate_hz);
  y << YAML::Key << "gyroscope_noise_density" << YAML::Value << format_double(n.gyroscope_noise_density);
  y << YAML::Key << "gyroscope_random_walk" << YAML::Value << format_double(n.gyroscope_random_walk);
  y << YAML::Key << "accelerometer_noise_density" << YAML::Value << format_double(n.accelerometer_noise_density);
  y << YAML::Key << "accelerometer_random_walk" << YAML::Value << format_double(n.accelerometer_random_walk);
  y << YAML::EndMap;
  y << YAML::Key << "provenance" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : info.provenance) y << YAML::Key << k << YAML::Value << YAML::DoubleQuoted << v;
  y << YAML::EndMap;
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

void check_finite(bool ok, const std::string& what) {
  if (!ok) throw Error("write_dataset: non-finite value in " + what);
}

}  // namespace

DatasetInfo read_dataset_info(const std::string& path) {
  detail::YamlReader y(path);
  const YAML::Node& root = y.root();
  DatasetInfo info;
  y.check_keys(root, "", {"format_version", "source", "rig", "radar", "imu", "provenance"});
  info.format_version = static_cast<int>(y.get_int(root, "format_version", "", kDatasetFormatVersion, true));
  if (y.ok() && info.format_version != kDatasetFormatVersion) {
    y.error(root["format_version"], "format_version",
            "unsupported version " + std::to_string(info.format_version) + " (this build reads " +
                std::to_string(kDatasetFormatVersion) + ")");
  }
  info.source = y.get_string(root, "source", "", "", true);
  if (!info.source.empty() && info.source != "simulation" && info.source != "recording" && info.source != "live") {
    y.error(root["source"], "source", "'" + info.source + "' is not one of simulation, recording, live");
  }
  if (YAML::Node rig = y.child(root, "rig", "", true)) {
    y.check_keys(rig, "rig", {"T_body_radar", "T_body_imu"});
    info.rig.T_body_radar = y.get_pose(rig, "T_body_radar", "rig", true);
    info.rig.T_body_imu = y.get_pose(rig, "T_body_imu", "rig", true);
  }
  if (YAML::Node radar = y.child(root, "radar", "", true)) {
    RadarSummary& r = info.radar;
    y.check_keys(radar, "radar",
                 {"model", "config", "frame_rate_hz", "range_resolution_m", "max_range_m",
                  "radial_velocity_resolution_mps", "max_radial_velocity_mps", "azimuth_fov_deg", "elevation_fov_deg"});
    r.model = y.get_string(radar, "model", "radar", "");
    r.config = y.get_string(radar, "config", "radar", "");
    r.frame_rate_hz = y.get_double(radar, "frame_rate_hz", "radar", 0.0, true);
    r.range_resolution_m = y.get_double(radar, "range_resolution_m", "radar", 0.0);
    r.max_range_m = y.get_double(radar, "max_range_m", "radar", 0.0);
    r.radial_velocity_resolution_mps = y.get_double(radar, "radial_velocity_resolution_mps", "radar", 0.0);
    r.max_radial_velocity_mps = y.get_double(radar, "max_radial_velocity_mps", "radar", 0.0);
    r.azimuth_fov_deg = y.get_double(radar, "azimuth_fov_deg", "radar", 0.0);
    r.elevation_fov_deg = y.get_double(radar, "elevation_fov_deg", "radar", 0.0);
  }
  if (YAML::Node imu = y.child(root, "imu", "", true)) {
    ImuNoise& n = info.imu;
    y.check_keys(imu, "imu",
                 {"update_rate", "gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
                  "accelerometer_random_walk"});
    n.update_rate_hz = y.get_double(imu, "update_rate", "imu", 0.0, true);
    n.gyroscope_noise_density = y.get_double(imu, "gyroscope_noise_density", "imu", 0.0, true);
    n.gyroscope_random_walk = y.get_double(imu, "gyroscope_random_walk", "imu", 0.0, true);
    n.accelerometer_noise_density = y.get_double(imu, "accelerometer_noise_density", "imu", 0.0, true);
    n.accelerometer_random_walk = y.get_double(imu, "accelerometer_random_walk", "imu", 0.0, true);
  }
  if (YAML::Node prov = y.child(root, "provenance", "", false)) {
    if (!prov.IsMap()) {
      y.error(prov, "provenance", "expected a mapping of names to text");
    } else {
      for (const auto& kv : prov) {
        const auto name = y.key_name(kv.first, "provenance");
        if (!name) continue;
        const std::string& k = *name;
        if (!kv.second.IsScalar()) {
          y.error(kv.second, "provenance." + k, "expected a scalar value");
        } else {
          info.provenance[k] = kv.second.Scalar();
        }
      }
    }
  }
  y.finish();
  return info;
}

ImuNoise read_kalibr_imu(const std::string& path) {
  detail::YamlReader y(path);
  YAML::Node map = y.root();
  std::string where;
  if (YAML::Node imu0 = detail::YamlReader::at(map, "imu0"); imu0 && imu0.IsMap()) {
    map = imu0;
    where = "imu0";
  }
  if (!map.IsMap()) {
    y.error(map, "", "expected a mapping with update_rate and the four noise densities (a Kalibr imu.yaml)");
    y.finish();
  }
  ImuNoise n;
  auto get = [&](const char* key) {
    const double v = y.get_double(map, key, where, 0.0, true);
    if (v < 0.0) y.error(detail::YamlReader::at(map, key), where.empty() ? key : where + "." + key, "must not be negative");
    return v;
  };
  n.update_rate_hz = get("update_rate");
  n.gyroscope_noise_density = get("gyroscope_noise_density");
  n.gyroscope_random_walk = get("gyroscope_random_walk");
  n.accelerometer_noise_density = get("accelerometer_noise_density");
  n.accelerometer_random_walk = get("accelerometer_random_walk");
  if (y.ok() && n.update_rate_hz <= 0.0) y.error(detail::YamlReader::at(map, "update_rate"), "update_rate", "must be positive");
  y.finish();
  return n;
}

void write_kalibr_imu(const std::string& path, const ImuNoise& n, const std::string& rostopic) {
  for (double v : {n.update_rate_hz, n.gyroscope_noise_density, n.gyroscope_random_walk,
                   n.accelerometer_noise_density, n.accelerometer_random_walk})
    check_finite(std::isfinite(v), path);
  std::string text;
  text += "# Kalibr IMU description (continuous-time noise), written by milli-rio\n";
  text += "#Accelerometers\n";
  text += "accelerometer_noise_density: " + format_double(n.accelerometer_noise_density) + "  # [m/s^2/sqrt(Hz)]\n";
  text += "accelerometer_random_walk: " + format_double(n.accelerometer_random_walk) + "  # [m/s^3/sqrt(Hz)]\n";
  text += "#Gyroscopes\n";
  text += "gyroscope_noise_density: " + format_double(n.gyroscope_noise_density) + "  # [rad/s/sqrt(Hz)]\n";
  text += "gyroscope_random_walk: " + format_double(n.gyroscope_random_walk) + "  # [rad/s^2/sqrt(Hz)]\n";
  text += "rostopic: " + rostopic + "\n";
  text += "update_rate: " + format_double(n.update_rate_hz) + "  # [Hz]\n";
  write_text_file(path, text);
}

Dataset read_dataset(const std::string& dir) {
  const fs::path d(dir);
  if (!fs::is_directory(d)) throw ParseError(dir, 0, "not a dataset folder (no such directory)");
  for (const char* f : {"dataset.yaml", "imu.csv", "radar_frames.csv", "radar.csv"}) require_file(d / f);
  Dataset ds;
  ds.info = read_dataset_info((d / "dataset.yaml").string());
  ds.imu = read_imu_csv((d / "imu.csv").string());
  ds.radar = read_radar((d / "radar_frames.csv").string(), (d / "radar.csv").string());
  if (fs::exists(d / "baro.csv")) ds.baro = read_baro_csv((d / "baro.csv").string());
  if (fs::exists(d / "groundtruth.tum")) ds.groundtruth = read_tum((d / "groundtruth.tum").string());
  return ds;
}

void append_imu_row(std::string& s, const ImuSample& m) {
  append_int(s, m.t);
  for (int i = 0; i < 3; ++i) s.push_back(','), append_double(s, m.gyro[i]);
  for (int i = 0; i < 3; ++i) s.push_back(','), append_double(s, m.accel[i]);
  s.push_back('\n');
}

void append_frame_row(std::string& s, const RadarScan& scan) {
  append_int(s, scan.t);
  s.push_back(',');
  append_int(s, static_cast<std::int64_t>(scan.frame));
  s.push_back(',');
  append_int(s, static_cast<std::int64_t>(scan.detections.size()));
  s.push_back('\n');
}

void append_baro_row(std::string& s, const BaroSample& m) {
  append_int(s, m.t);
  s.push_back(',');
  append_double(s, m.pressure_pa);
  s.push_back('\n');
}

void append_detection_rows(std::string& s, const RadarScan& scan, bool with_truth) {
  for (const auto& det : scan.detections) {
    append_int(s, scan.t);
    s.push_back(',');
    append_int(s, static_cast<std::int64_t>(scan.frame));
    for (double v : {det.p_radar.x(), det.p_radar.y(), det.p_radar.z(), det.doppler_mps, det.snr_db, det.noise_db}) {
      s.push_back(',');
      append_double(s, v);
    }
    if (with_truth) {
      s.push_back(',');
      s.append(to_string(det.truth->source));
      s.push_back(',');
      append_int(s, det.truth->surface_id);
    }
    s.push_back('\n');
  }
}

void write_dataset(const std::string& dir, const Dataset& ds) {
  // Validate first so a bad dataset leaves no half-written folder behind.
  bool any_truth = false, all_truth = true;
  for (std::size_t i = 0; i < ds.imu.size(); ++i) {
    const auto& s = ds.imu[i];
    check_finite(s.gyro.allFinite() && s.accel.allFinite(), "IMU sample " + std::to_string(i));
    if (i > 0 && s.t <= ds.imu[i - 1].t) {
      throw Error("write_dataset: IMU sample " + std::to_string(i) + " at " + std::to_string(s.t) +
                  " ns is not after the previous one");
    }
  }
  for (std::size_t i = 0; i < ds.radar.size(); ++i) {
    const auto& scan = ds.radar[i];
    if (i > 0 && (scan.t <= ds.radar[i - 1].t || scan.frame <= ds.radar[i - 1].frame)) {
      throw Error("write_dataset: radar frame " + std::to_string(scan.frame) + " at " + std::to_string(scan.t) +
                  " ns is not after the previous frame in time and frame number");
    }
    for (const auto& det : scan.detections) {
      check_finite(det.p_radar.allFinite() && std::isfinite(det.doppler_mps) && std::isfinite(det.snr_db) &&
                       std::isfinite(det.noise_db),
                   "radar frame " + std::to_string(scan.frame));
      any_truth |= det.truth.has_value();
      all_truth &= det.truth.has_value();
    }
  }
  if (any_truth && !all_truth) {
    throw Error("write_dataset: some detections carry simulation truth and others do not; all or none must");
  }
  for (std::size_t i = 0; i < ds.baro.size(); ++i) {
    const BaroSample& b = ds.baro[i];
    if (!b.valid())
      throw Error("write_dataset: barometer sample " + std::to_string(i) + " has pressure " +
                  format_double(b.pressure_pa) + " Pa (finite and positive expected)");
    if (i > 0 && b.t <= ds.baro[i - 1].t) {
      throw Error("write_dataset: barometer sample " + std::to_string(i) + " at " + std::to_string(b.t) +
                  " ns is not after the previous one");
    }
  }

  fs::create_directories(dir);
  const fs::path d(dir);
  write_text_file((d / "dataset.yaml").string(), dataset_yaml(ds.info));

  std::string s = std::string(kImuCsvHeader) + "\n";
  for (const auto& m : ds.imu) append_imu_row(s, m);
  write_text_file((d / "imu.csv").string(), s);

  s = "t_ns,frame,num_detections\n";
  for (const auto& scan : ds.radar) append_frame_row(s, scan);
  write_text_file((d / "radar_frames.csv").string(), s);

  s = "t_ns,frame,x,y,z,doppler,snr_db,noise_db";
  s += any_truth ? ",source,surface\n" : "\n";
  for (const auto& scan : ds.radar) append_detection_rows(s, scan, any_truth);
  write_text_file((d / "radar.csv").string(), s);

  const fs::path baro = d / "baro.csv";
  if (!ds.baro.empty()) {
    s = std::string(kBaroCsvHeader) + "\n";
    for (const auto& b : ds.baro) append_baro_row(s, b);
    write_text_file(baro.string(), s);
  } else if (fs::exists(baro)) {
    fs::remove(baro);  // a barometer this dataset lacks
  }

  const fs::path gt = d / "groundtruth.tum";
  if (ds.groundtruth) {
    write_tum(gt.string(), *ds.groundtruth);
  } else if (fs::exists(gt)) {
    fs::remove(gt);  // a stale ground truth from an earlier write would claim truth this dataset lacks
  }
}

namespace {

/// Cuts a partial last line (no newline) off `text`; returns the bytes removed.
std::size_t cut_partial_line(std::string& text) {
  const std::size_t end = text.rfind('\n');
  const std::size_t keep = end == std::string::npos ? 0 : end + 1;
  const std::size_t cut = text.size() - keep;
  text.resize(keep);
  return cut;
}

/// The frame number (second field) of a CSV row, if it parses.
std::optional<std::int64_t> frame_field(std::string_view row) {
  const auto f = split(row, ',');
  if (f.size() < 2) return std::nullopt;
  std::int64_t v = 0;
  if (to_int64(trim(f[1]), v) != NumberError::kNone) return std::nullopt;
  return v;
}

}  // namespace

DatasetRepair repair_dataset_tail(const std::string& dir) {
  const fs::path d(dir);
  if (!fs::is_directory(d)) throw ParseError(dir, 0, "not a dataset folder (no such directory)");
  DatasetRepair rep;
  std::string imu = read_text_file((d / "imu.csv").string()),
              frames = read_text_file((d / "radar_frames.csv").string()),
              radar = read_text_file((d / "radar.csv").string());
  rep.imu_bytes_cut = cut_partial_line(imu);
  rep.frames_bytes_cut = cut_partial_line(frames);
  rep.radar_bytes_cut = cut_partial_line(radar);
  const fs::path baro_path = d / "baro.csv";
  if (fs::exists(baro_path)) {
    std::string baro = read_text_file(baro_path.string());
    rep.baro_bytes_cut = cut_partial_line(baro);
    if (rep.baro_bytes_cut) write_text_file(baro_path.string(), baro);
  }
  // The last frame radar_frames.csv vouches for (none when only the header row is there).
  std::optional<std::int64_t> last_frame;
  const auto frame_rows = split(frames, '\n');
  for (std::size_t i = frame_rows.size(); i-- > 1;) {
    if (!trim(frame_rows[i]).empty()) {
      last_frame = frame_field(frame_rows[i]);
      break;
    }
  }
  // Drop trailing detection rows of later frames (written before the frame row that never came).
  std::size_t end = radar.size();
  while (end > 0) {
    const std::size_t nl = end >= 2 ? radar.rfind('\n', end - 2) : std::string::npos;
    if (nl == std::string::npos) break;  // what is left is the header row
    const auto frame = frame_field(std::string_view(radar).substr(nl + 1, end - nl - 1));
    if (!frame || (last_frame && *frame <= *last_frame)) break;
    ++rep.orphan_detections;
    end = nl + 1;
  }
  radar.resize(end);
  if (rep.imu_bytes_cut) write_text_file((d / "imu.csv").string(), imu);
  if (rep.frames_bytes_cut) write_text_file((d / "radar_frames.csv").string(), frames);
  if (rep.radar_bytes_cut || rep.orphan_detections) write_text_file((d / "radar.csv").string(), radar);
  return rep;
}

double doppler_bin_mps(const Dataset& ds, bool* inferred) {
  if (inferred) *inferred = false;
  if (ds.info.radar.radial_velocity_resolution_mps > 0) return ds.info.radar.radial_velocity_resolution_mps;
  DopplerBinTracker tracker;
  for (const auto& scan : ds.radar) tracker.add(scan);
  const double bin = tracker.bin_mps();
  if (inferred) *inferred = bin > 0;
  return bin;
}

double range_step_m(const Dataset& ds, bool* inferred) {
  if (inferred) *inferred = false;
  if (ds.info.radar.range_resolution_m > 0) return ds.info.radar.range_resolution_m;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Distinct ranges to 0.01 mm (a float's x, y, z read one bin's range to within microns).
  constexpr std::size_t kMaxValues = 20000;  // a quantised stream has a few hundred: this one is not
  std::set<long long> distinct;
  for (const auto& scan : ds.radar)
    for (const auto& d : scan.detections) {
      const double r = d.p_radar.norm();
      if (!std::isfinite(r)) continue;
      distinct.insert(std::llround(r * 1e5));
      if (distinct.size() > kMaxValues) return kNaN;
    }
  // Gaps between neighbouring distinct ranges; values within 1 mm of the last kept one are the same bin read
  // twice (the float's rounding).
  std::vector<double> gaps;
  long long prev = distinct.empty() ? 0 : *distinct.begin();
  for (long long v : distinct) {
    if (v - prev <= 100) continue;
    gaps.push_back(static_cast<double>(v - prev) * 1e-5);
    prev = v;
  }
  if (gaps.size() < 10) return kNaN;
  const double step = *std::min_element(gaps.begin(), gaps.end());
  const auto whole = std::count_if(gaps.begin(), gaps.end(), [step](double g) {
    return std::abs(g / step - std::round(g / step)) < 0.02 * std::max(1.0, std::round(g / step));
  });
  if (static_cast<double>(whole) < 0.95 * static_cast<double>(gaps.size())) return kNaN;
  if (inferred) *inferred = true;
  return step;
}

}  // namespace mrio
