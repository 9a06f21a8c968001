#include "estimator/updaters/registration.hpp"

#include <algorithm>

namespace mrio {

RegistrationUpdater::RegistrationUpdater(const RegistrationConfig& config, const AssociationConfig& association,
                                         const MatcherConfig& matcher)
    : config_(config),
      association_(association),
      matcher_config_(matcher),
      matcher_(std::make_unique<ScanMatcher>(matcher)) {}

RegistrationUpdater::~RegistrationUpdater() = default;

UpdaterResult RegistrationUpdater::update(Ukf& ukf, const ScanContext& ctx) {
  const RadarScan& scan = *ctx.scan;
  const Eigen::Isometry3d& T_br = ctx.T_body_radar;
  matches_.clear();
  used_body_.clear();
  std::vector<Eigen::Matrix3d> cov;
  const auto use_point = [&](const RadarDetection& d) {
    used_body_.push_back(T_br * d.p_radar);
    cov.push_back(T_br.linear() * radar_point_covariance(d.p_radar, matcher_config_.point_noise) *
                  T_br.linear().transpose());
  };
  if (config_.use_association && previous_) {
    const Eigen::Isometry3d T_wr_prev = ctx.T_world_body_prev * T_br;
    const Eigen::Isometry3d T_wr_pred = ukf.state().T_world_body() * T_br;
    const AssociationResult a = associate_scans(*previous_, scan, association_, T_wr_pred.inverse() * T_wr_prev);
    matches_ = a.matches;
    for (const auto& m : a.matches) use_point(scan.detections[static_cast<std::size_t>(m.current)]);
  } else {
    for (const auto& d : scan.detections) use_point(d);
  }
  const ScanMatchResult r = matcher_->match(used_body_, ukf.state().T_world_body(), cov);
  if (!r.converged)
    return refused(name(), !matcher_->has_map()                      ? "no map"
                           : r.points < matcher_config_.min_points ? "too few points"
                                                                   : "not converged");
  Matrix6d R = r.covariance;
  const double pf = config_.position_floor_m, rf = config_.rotation_floor_rad, vf = config_.vertical_floor_m;
  for (int i = 0; i < 3; ++i) {
    R(i, i) = std::max(R(i, i), pf * pf);
    R(3 + i, 3 + i) = std::max(R(3 + i, 3 + i), rf * rf);
  }
  // World-vertical position from sparse radar is weak (coarse elevation): floor its variance apart.
  R(2, 2) = std::max(R(2, 2), vf * vf);
  const StateLayout& L = ukf.layout();
  if (!L.has(StateBlock::kTimeOffset) && !L.has(StateBlock::kExtrinsicRotation))
    return result_of(name(), ukf.update_pose([](const NavState& x) { return x.T_world_body(); }, r.T_world_body, R,
                                             config_.gate_chi2));
  const Eigen::Isometry3d T_rb_used = T_br.inverse();
  const auto h = [&](const NavState& s) -> Eigen::Isometry3d {
    return at_scan_time(s, ctx).T_world_body() * s.T_body_radar() * T_rb_used;
  };
  return result_of(name(), ukf.update_pose(h, r.T_world_body, R, config_.gate_chi2));
}

void RegistrationUpdater::finish_scan(const RadarScan& scan, const Eigen::Isometry3d& T_world_body,
                                      const Eigen::Isometry3d& T_br, bool updated) {
  const double t_s = ns_to_seconds(scan.t);
  if (updated) {
    // The map takes every point: radar maps are sparse, and ghosts do not pile up where the walls are.
    std::vector<Eigen::Vector3d> all_body;
    for (const auto& d : scan.detections)
      if (d.snr_db >= association_.min_intensity_db) all_body.push_back(T_br * d.p_radar);
    const bool all = config_.map_all_points || !config_.use_association;
    if (matcher_->maybe_add_keyframe(all ? all_body : used_body_, T_world_body, t_s)) ++keyframes_;
  }
  if (!matcher_->has_map()) {
    // The first scan (or a run that has not yet matched anything) seeds the map with every point.
    std::vector<Eigen::Vector3d> all;
    for (const auto& d : scan.detections) all.push_back(T_br * d.p_radar);
    if (matcher_->maybe_add_keyframe(all, T_world_body, t_s)) ++keyframes_;
  }
  previous_ = scan;
}

}  // namespace mrio
