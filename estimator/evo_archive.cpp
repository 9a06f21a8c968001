#include "estimator/evo_archive.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"
#include "estimator/time.hpp"

namespace mrio {

namespace {

void put16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>(v >> 8));
}

void put32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

std::uint32_t crc32(const std::string& data) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : data) c = table[(c ^ b) & 0xff] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", ch);
          out += buf;
        } else {
          out.push_back(ch);
        }
    }
  }
  return out + "\"";
}

// evo's title of a translational APE (main_ape.py) for each alignment.
std::string title_of(Alignment a) {
  std::string t = "APE w.r.t. translation part (m)";
  switch (a) {
    case Alignment::kNone: return t + "\n(not aligned)";
    case Alignment::kOrigin: return t + "\n(with origin alignment)";
    case Alignment::kOriginYaw: return t + "\n(with origin position and yaw alignment)";
    case Alignment::kSE3: return t + "\n(with SE(3) Umeyama alignment)";
    case Alignment::kSim3: return t + "\n(with Sim(3) Umeyama alignment)";
  }
  return t;
}

std::vector<double> accumulated(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<double> d(poses.size(), 0.0);
  for (std::size_t k = 1; k < poses.size(); ++k)
    d[k] = d[k - 1] + (poses[k].translation() - poses[k - 1].translation()).norm();
  return d;
}

std::string tum_text(const std::vector<TimeNs>& times, const std::vector<Eigen::Isometry3d>& poses) {
  std::string out;
  for (std::size_t k = 0; k < poses.size(); ++k) out += tum_row(StampedPose::from_isometry(times[k], poses[k]));
  return out;
}

}  // namespace

std::string npy_float64(const std::vector<double>& values, const std::vector<std::size_t>& shape) {
  std::string dims;
  std::size_t n = 1;
  for (std::size_t s : shape) dims += std::to_string(s) + ", ", n *= s;
  if (shape.size() > 1) dims.resize(dims.size() - 2);  // (4, 4); a 1-D shape keeps its comma: (n,)
  if (n != values.size()) throw Error("npy: shape holds " + std::to_string(n) + " values, not " + std::to_string(values.size()));
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + dims + "), }";
  // magic (6) + version (2) + length (2) + header + '\n', padded with spaces to a multiple of 64
  while ((10 + header.size() + 1) % 64 != 0) header.push_back(' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  put16(out, static_cast<std::uint16_t>(header.size()));
  out += header;
  for (double v : values) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xff));
  }
  return out;
}

std::string zip_store(const std::vector<std::pair<std::string, std::string>>& entries) {
  constexpr std::uint16_t kTime = 0, kDate = (0 << 9) | (1 << 5) | 1;  // 1980-01-01 00:00
  std::string out, central;
  for (const auto& [name, data] : entries) {
    if (data.size() > 0xFFFFFFFFu || out.size() > 0xFFFFFFFFu) throw Error("zip: " + name + " needs ZIP64");
    const std::uint32_t crc = crc32(data), size = static_cast<std::uint32_t>(data.size());
    const auto offset = static_cast<std::uint32_t>(out.size());
    put32(out, 0x04034b50);
    for (std::uint16_t v : {std::uint16_t{20}, std::uint16_t{0}, std::uint16_t{0}, kTime, kDate}) put16(out, v);
    put32(out, crc), put32(out, size), put32(out, size);
    put16(out, static_cast<std::uint16_t>(name.size())), put16(out, 0);
    out += name;
    out += data;
    put32(central, 0x02014b50);
    for (std::uint16_t v : {std::uint16_t{20}, std::uint16_t{20}, std::uint16_t{0}, std::uint16_t{0}, kTime, kDate})
      put16(central, v);
    put32(central, crc), put32(central, size), put32(central, size);
    put16(central, static_cast<std::uint16_t>(name.size()));
    for (int k = 0; k < 4; ++k) put16(central, 0);  // extra, comment, disk, internal attributes
    put32(central, 0), put32(central, offset);       // external attributes, local header
    central += name;
  }
  const auto cd_offset = static_cast<std::uint32_t>(out.size()), cd_size = static_cast<std::uint32_t>(central.size());
  out += central;
  put32(out, 0x06054b50);
  put16(out, 0), put16(out, 0);
  put16(out, static_cast<std::uint16_t>(entries.size())), put16(out, static_cast<std::uint16_t>(entries.size()));
  put32(out, cd_size), put32(out, cd_offset);
  put16(out, 0);
  return out;
}

void write_evo_ape_archive(const std::string& path, const Trajectory& reference, const Trajectory& estimate,
                           const EvalConfig& config, const std::string& ref_name, const std::string& est_name) {
  const AlignedPairs ap = align_pairs(reference, estimate, config);
  EvalConfig ate_only = config;
  ate_only.rpe_segments_m.clear();  // the archive holds the APE only
  write_evo_ape_archive(path, ap, evaluate_pairs(ap, reference.size(), estimate.size(), ate_only), ref_name, est_name);
}

void write_evo_ape_archive(const std::string& path, const AlignedPairs& ap, const EvalResult& r,
                           const std::string& ref_name, const std::string& est_name) {
  const ErrorStats& s = r.ate_trans_m;
  double sse = 0.0;
  for (double e : r.trans_errors_m) sse += e * e;
  const std::string info = "{\"title\": " + json_string(title_of(r.alignment)) + ", \"ref_name\": " +
                           json_string(ref_name) + ", \"est_name\": " + json_string(est_name) +
                           ", \"label\": \"APE (m)\"}";
  const std::string stats = "{\"rmse\": " + format_double(s.rmse) + ", \"mean\": " + format_double(s.mean) +
                            ", \"median\": " + format_double(s.median) + ", \"std\": " + format_double(s.std) +
                            ", \"min\": " + format_double(s.min) + ", \"max\": " + format_double(s.max) +
                            ", \"sse\": " + format_double(sse) + "}";
  const std::size_t n = r.trans_errors_m.size();
  std::vector<double> stamps, since_start;
  for (TimeNs t : ap.estimate_times) {
    stamps.push_back(ns_to_seconds(t));
    since_start.push_back(ns_to_seconds(t - ap.estimate_times.front()));
  }
  std::vector<std::pair<std::string, std::string>> entries = {
      {"info.json", info},
      {"stats.json", stats},
      {"error_array.npy", npy_float64(r.trans_errors_m, {n})},
      {"seconds_from_start.npy", npy_float64(since_start, {n})},
      {"timestamps.npy", npy_float64(stamps, {n})},
      {"distances_from_start.npy", npy_float64(accumulated(ap.T_world_ref), {n})},
      {"distances.npy", npy_float64(accumulated(ap.T_world_est), {n})},
  };
  if (r.alignment != Alignment::kNone) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = ap.alignment.scale * ap.alignment.R;
    T.topRightCorner<3, 1>() = ap.alignment.t;
    std::vector<double> rows;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) rows.push_back(T(i, j));
    entries.emplace_back("alignment_transformation_sim3.npy", npy_float64(rows, {4, 4}));
  }
  namespace fs = std::filesystem;
  entries.emplace_back(fs::path(ref_name).filename().string() + ".tum", tum_text(ap.times, ap.T_world_ref));
  entries.emplace_back(fs::path(est_name).filename().string() + ".tum", tum_text(ap.estimate_times, ap.T_world_est));
  write_text_file(path, zip_store(entries));
}

}  // namespace mrio
