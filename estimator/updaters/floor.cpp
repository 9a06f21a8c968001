#include "estimator/updaters/floor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrio {

double densest_band(std::vector<double> h, double band) {
  if (h.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(h.begin(), h.end());
  // The window [h[i], h[i] + 2 band] holding most heights (the lowest such), then a mean shift from its mean.
  std::size_t best = 0, best_n = 0;
  for (std::size_t i = 0, j = 0; i < h.size(); ++i) {
    while (j < h.size() && h[j] <= h[i] + 2.0 * band) ++j;
    if (j - i > best_n) {
      best_n = j - i;
      best = i;
    }
  }
  double c = 0.0;
  for (std::size_t i = best; i < best + best_n; ++i) c += h[i];
  c /= static_cast<double>(best_n);
  for (int iter = 0; iter < 20; ++iter) {
    const auto lo = std::lower_bound(h.begin(), h.end(), c - band);
    const auto hi = std::upper_bound(h.begin(), h.end(), c + band);
    if (lo == hi) break;
    double sum = 0.0;
    for (auto it = lo; it != hi; ++it) sum += *it;
    const double next = sum / static_cast<double>(hi - lo);
    if (std::abs(next - c) < 1e-4) {
      c = next;
      break;
    }
    c = next;
  }
  return c;
}

namespace {

// A return in the world frame, as the state x sees it.
Eigen::Vector3d in_world(const NavState& x, const Eigen::Vector3d& p_radar) {
  return x.q_world_body * (x.q_body_radar * p_radar + x.p_body_radar) + x.p_world;
}

}  // namespace

UpdaterResult FloorUpdater::update(Ukf& ukf, const ScanContext& ctx) {
  const int of = ukf.layout().offset(StateBlock::kFloorHeight);
  if (!ctx.scan || of < 0) return not_attempted(name());
  const NavState& x = ukf.state();
  const double radar_z = in_world(x, Eigen::Vector3d::Zero()).z();
  const auto usable = [&](const Eigen::Vector3d& p_radar, double z) {
    return p_radar.norm() < config_.max_range_m && z < radar_z - config_.min_below_radar_m;
  };

  if (!located(ukf)) {
    for (const auto& d : ctx.scan->detections) {
      if (d.p_radar.norm() >= config_.max_range_m) continue;
      const double z = in_world(x, d.p_radar).z();
      if (z < radar_z - config_.min_below_radar_m) below_.push_back(z - x.p_world.z());
      if (z < radar_z + config_.band_m) around_.push_back(z - x.p_world.z());
    }
    if (below_.size() < static_cast<std::size_t>(std::max(config_.init_points, 1))) return not_attempted(name());
    const double offset = densest_band(below_, config_.band_m);
    // A floor is a layer: its band holds more returns than the band-wide layers above it (walls and objects
    // spread over heights, and most returns lie near the radar's own height, so without a floor in view the
    // densest band below the radar is the one nearest it). Otherwise gather again.
    const auto count = [](const std::vector<double>& h, double lo, double hi) {
      return std::count_if(h.begin(), h.end(), [&](double v) { return v >= lo && v <= hi; });
    };
    const auto in_band = count(below_, offset - config_.band_m, offset + config_.band_m);
    const auto above = count(around_, offset + config_.band_m, offset + 3.0 * config_.band_m);
    below_.clear();
    around_.clear();
    if (static_cast<double>(in_band) < config_.min_peak_ratio * static_cast<double>(above))
      return not_attempted(name());
    // A new landmark: the floor at the body's height plus the offset the returns give, so correlated with
    // everything the body's height is.
    NavState y = x;
    y.floor_height_m = x.p_world.z() + offset;
    StateCov P = ukf.covariance();
    const int oz = ukf.layout().offset(StateBlock::kPosition) + 2;
    P.row(of) = P.row(oz);
    P.col(of) = P.col(oz);
    P(of, of) = P(oz, oz) + config_.scene_sigma_m * config_.scene_sigma_m;
    ukf.reset(y, P);
    return not_attempted(name());
  }

  // The floor's returns, chosen with the mean state; weighted by their height errors. Their heights below the
  // body are taken at the mean attitude and extrinsic: a tilt error moves the far returns' heights by metres times
  // its angle, and the band's mean is off the floor by centimetres that vary along the path, so read as tilt it
  // pitches the filter by a degree and the accelerometer's gravity runs the velocity off with it. This measures
  // height only; the gravity update keeps the tilt. The tilt's own uncertainty (metres of range times its sigma)
  // is left out of the noise: counted in, the tuning runs lost 0.5 cm ATE and 0.06 deg (docs/filter.md).
  double w_sum = 0.0, dz_sum = 0.0;
  int n = 0;
  for (const auto& d : ctx.scan->detections) {
    const double z = in_world(x, d.p_radar).z();
    if (!usable(d.p_radar, z) || std::abs(z - x.floor_height_m) > config_.band_m) continue;
    const double s = std::hypot(config_.point_sigma_m, config_.elevation_sigma_rad * d.p_radar.norm());
    const double w = 1.0 / (s * s);
    w_sum += w;
    dz_sum += w * (z - x.p_world.z());
    ++n;
  }
  if (n < config_.min_points) return refused(name(), "too few floor points");
  const double below_body = dz_sum / w_sum;  // the floor returns' mean height relative to the body [m]
  const auto h = [&](const NavState& s) -> Eigen::VectorXd {
    Eigen::VectorXd out(1);
    out[0] = at_scan_time(s, ctx).p_world.z() + below_body - s.floor_height_m;
    return out;
  };
  Eigen::VectorXd z = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd R(1, 1);
  R(0, 0) = 1.0 / w_sum + config_.scene_sigma_m * config_.scene_sigma_m;
  return result_of(name(), ukf.update_vector(h, z, R, config_.gate_chi2));
}

}  // namespace mrio
