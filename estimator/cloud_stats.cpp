#include "estimator/cloud_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace mrio {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double ratio(double num, double den) {
  return den > 0 ? num / den : kNaN;
}

enum class FrameKind { kOther, kStill, kMoving };

double spread(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double mean = 0, sq = 0;
  for (double a : v) mean += a;
  mean /= static_cast<double>(v.size());
  for (double a : v) sq += (a - mean) * (a - mean);
  return std::sqrt(sq / static_cast<double>(v.size()));
}

/// How many of the scan's points have a partner of the same Doppler within cos_max of their direction whose range
/// is one step off (to a quarter step).
std::size_t range_pairs(const RadarScan& scan, double step, double cos_max) {
  std::size_t n = 0;
  for (const auto& a : scan.detections) {
    const double ra = a.p_radar.norm();
    n += std::any_of(scan.detections.begin(), scan.detections.end(), [&](const RadarDetection& b) {
      const double rb = b.p_radar.norm();
      return &a != &b && ra > 0 && rb > 0 && std::abs(a.doppler_mps - b.doppler_mps) < 1e-6 &&
             std::abs(std::abs(ra - rb) - step) < 0.25 * step && a.p_radar.dot(b.p_radar) >= cos_max * ra * rb;
    });
  }
  return n;
}

/// Share of a's points with a point of b within r (a and b in the radar frame).
std::pair<std::size_t, std::size_t> persisting(const RadarScan& a, const RadarScan& b, double r) {
  std::size_t kept = 0;
  for (const auto& p : a.detections) {
    for (const auto& q : b.detections) {
      if ((p.p_radar - q.p_radar).squaredNorm() <= r * r) {
        ++kept;
        break;
      }
    }
  }
  return {kept, a.detections.size()};
}

}  // namespace

CloudStats compute_cloud_stats(const Dataset& ds, const CloudStatsConfig& c) {
  CloudStats s;
  s.frames = ds.radar.size();
  std::vector<double> snr_all;
  for (const auto& scan : ds.radar)
    for (const auto& d : scan.detections) snr_all.push_back(d.snr_db);
  s.points = snr_all.size();
  s.snr_floor_db = quantile(snr_all, c.floor_quantile);
  s.doppler_bin_mps = doppler_bin_mps(ds, &s.doppler_bin_inferred);
  const double bin = s.doppler_bin_mps;

  std::vector<FrameKind> kind(ds.radar.size(), FrameKind::kOther);
  s.range_step_m = range_step_m(ds, &s.range_step_inferred);
  const double cos_pair = std::cos(c.pair_angle_deg * M_PI / 180.0);
  std::size_t paired = 0;
  std::vector<double> ranges_moving, azimuth_moving, elevation_moving, snr_moving;
  double inlier_sq = 0, near = 0, points_moving = 0, points_still = 0, off_zero = 0;
  std::size_t inliers = 0, outliers = 0, clustered = 0;
  for (std::size_t k = 0; k < ds.radar.size(); ++k) {
    const RadarScan& scan = ds.radar[k];
    for (const auto& d : scan.detections) near += d.p_radar.norm() < c.near_range_m;
    if (s.range_step_m > 0) paired += range_pairs(scan, s.range_step_m, cos_pair);
    const auto n = static_cast<int>(scan.detections.size());
    const auto zero = std::count_if(scan.detections.begin(), scan.detections.end(),
                                    [&](const RadarDetection& d) { return std::abs(d.doppler_mps) <= c.still_doppler_mps; });
    const bool zero_doppler = n >= c.still_min_points && static_cast<double>(zero) >= c.still_fraction * n;
    // The fit only for frames the Doppler alone does not call still.
    const EgoVelocityResult fit = zero_doppler ? EgoVelocityResult{} : estimate_ego_velocity(scan, c.doppler, c.seed + k);
    if (zero_doppler || (fit.valid && fit.v_radar.norm() <= c.still_speed_mps)) {
      kind[k] = FrameKind::kStill;
      ++s.frames_still;
      points_still += n;
      // More than off_zero_bins bins: the chip reports whole bins, so the cut sits half a bin beyond.
      if (bin > 0)
        for (const auto& d : scan.detections) off_zero += std::abs(d.doppler_mps) > (c.off_zero_bins + 0.5) * bin;
      continue;
    }
    if (!fit.valid || fit.v_radar.norm() < c.moving_min_speed_mps) continue;
    kind[k] = FrameKind::kMoving;
    ++s.frames_moving;
    points_moving += n;
    std::vector<const RadarDetection*> off;
    for (const auto& d : scan.detections) {
      const double range = d.p_radar.norm();
      if (range <= 0) continue;
      ranges_moving.push_back(range);
      azimuth_moving.push_back(std::atan2(d.p_radar.y(), d.p_radar.x()) * 180.0 / M_PI);
      elevation_moving.push_back(std::asin(std::clamp(d.p_radar.z() / range, -1.0, 1.0)) * 180.0 / M_PI);
      snr_moving.push_back(d.snr_db - s.snr_floor_db);
      const double residual = d.doppler_mps + (d.p_radar / range).dot(fit.v_radar);
      if (std::abs(residual) <= c.doppler.inlier_threshold_mps) inlier_sq += residual * residual, ++inliers;
      if (std::abs(residual) > c.outlier_mps) off.push_back(&d);
    }
    outliers += off.size();
    for (const auto* a : off) {
      clustered += std::any_of(off.begin(), off.end(), [&](const RadarDetection* b) {
        return a != b && (a->p_radar - b->p_radar).norm() <= c.cluster_radius_m;
      });
    }
  }
  s.points_per_frame_moving = ratio(points_moving, static_cast<double>(s.frames_moving));
  s.points_per_frame_still = ratio(points_still, static_cast<double>(s.frames_still));
  s.median_range_moving_m = quantile(ranges_moving, 0.5);
  s.azimuth_sd_moving_deg = spread(azimuth_moving);
  s.elevation_sd_moving_deg = spread(elevation_moving);
  s.doppler_residual_rms_mps = inliers ? std::sqrt(inlier_sq / static_cast<double>(inliers)) : kNaN;
  s.outlier_share_moving = ratio(static_cast<double>(outliers), points_moving);
  s.outliers_clustered = ratio(static_cast<double>(clustered), static_cast<double>(outliers));
  s.off_zero_share_still = bin > 0 ? ratio(off_zero, points_still) : kNaN;  // false for NaN
  s.median_snr_above_floor_moving_db = quantile(snr_moving, 0.5);
  s.share_within_3db_of_floor_moving =
      ratio(static_cast<double>(std::count_if(snr_moving.begin(), snr_moving.end(), [](double x) { return x <= 3.0; })),
            static_cast<double>(snr_moving.size()));
  s.near_share = ratio(near, static_cast<double>(s.points));
  s.range_pair_share = s.range_step_m > 0 ? ratio(static_cast<double>(paired), static_cast<double>(s.points)) : kNaN;

  std::size_t kept[2] = {0, 0}, total[2] = {0, 0};
  for (std::size_t k = 0; k + 1 < ds.radar.size(); ++k) {
    if (kind[k] == FrameKind::kOther || kind[k] != kind[k + 1]) continue;
    const int i = kind[k] == FrameKind::kStill ? 0 : 1;
    const auto [a, b] = persisting(ds.radar[k], ds.radar[k + 1], c.persistence_radius_m);
    kept[i] += a;
    total[i] += b;
  }
  s.persistence_still = ratio(static_cast<double>(kept[0]), static_cast<double>(total[0]));
  s.persistence_moving = ratio(static_cast<double>(kept[1]), static_cast<double>(total[1]));
  return s;
}

namespace {

/// A quantisation step's cell: its value, and whether the data gave it rather than dataset.yaml.
std::string step_text(double step, bool inferred) {
  if (std::isnan(step)) return "unknown";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f%s", step, inferred ? " (from the data)" : "");
  return buf;
}

}  // namespace

std::string format_cloud_stats(const std::vector<std::string>& names, const std::vector<CloudStats>& stats) {
  std::string out = "| statistic |";
  for (const auto& n : names) {
    out += " ";
    out += n;
    out += " |";
  }
  out += "\n|---|";
  for (std::size_t i = 0; i < names.size(); ++i) out += "---|";
  out += "\n";
  auto row = [&](const char* what, const char* fmt, auto get) {
    out += "| ";
    out += what;
    out += " |";
    for (const auto& s : stats) {
      const double v = get(s);
      char buf[64];
      if (std::isnan(v))
        std::snprintf(buf, sizeof buf, " - |");
      else
        std::snprintf(buf, sizeof buf, fmt, v);
      out += buf;
    }
    out += "\n";
  };
  // A row whose cells are text rather than one number.
  auto text_row = [&](const char* what, auto cell) {
    out += "| ";
    out += what;
    out += " |";
    for (const auto& s : stats) {
      out += " ";
      out += cell(s);
      out += " |";
    }
    out += "\n";
  };
  text_row("frames (all / moving / still)", [](const CloudStats& s) {
    return std::to_string(s.frames) + " / " + std::to_string(s.frames_moving) + " / " + std::to_string(s.frames_still);
  });
  row("points per frame, moving", " %.1f |", [](const CloudStats& s) { return s.points_per_frame_moving; });
  row("points per frame, still", " %.1f |", [](const CloudStats& s) { return s.points_per_frame_still; });
  row("median range, moving [m]", " %.2f |", [](const CloudStats& s) { return s.median_range_moving_m; });
  row("azimuth spread, moving [deg sd]", " %.1f |", [](const CloudStats& s) { return s.azimuth_sd_moving_deg; });
  row("elevation spread, moving [deg sd]", " %.1f |", [](const CloudStats& s) { return s.elevation_sd_moving_deg; });
  row("Doppler residual of consistent points [m/s rms]", " %.3f |", [](const CloudStats& s) { return s.doppler_residual_rms_mps; });
  row("Doppler outliers, moving [share of points]", " %.3f |", [](const CloudStats& s) { return s.outlier_share_moving; });
  row("outliers clustered [share]", " %.2f |", [](const CloudStats& s) { return s.outliers_clustered; });
  row("persistence, still", " %.2f |", [](const CloudStats& s) { return s.persistence_still; });
  row("persistence, moving", " %.2f |", [](const CloudStats& s) { return s.persistence_moving; });
  row("points off zero Doppler, still [share]", " %.4f |", [](const CloudStats& s) { return s.off_zero_share_still; });
  text_row("Doppler bin [m/s]",
           [](const CloudStats& s) { return step_text(s.doppler_bin_mps, s.doppler_bin_inferred); });
  row("detection floor [dB SNR]", " %.1f |", [](const CloudStats& s) { return s.snr_floor_db; });
  row("median SNR above the floor, moving [dB]", " %.1f |", [](const CloudStats& s) { return s.median_snr_above_floor_moving_db; });
  row("within 3 dB of the floor, moving [share]", " %.2f |", [](const CloudStats& s) { return s.share_within_3db_of_floor_moving; });
  row("points under the near range [share]", " %.4f |", [](const CloudStats& s) { return s.near_share; });
  text_row("range step [m]", [](const CloudStats& s) { return step_text(s.range_step_m, s.range_step_inferred); });
  row("points in a range pair [share]", " %.3f |", [](const CloudStats& s) { return s.range_pair_share; });
  return out;
}

}  // namespace mrio
