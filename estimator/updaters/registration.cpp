#include "estimator/updaters/registration.hpp"

#include <algorithm>
#include <array>
#include <cmath>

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
  used_cov_.clear();
  const auto use_point = [&](const RadarDetection& d) {
    used_body_.push_back(T_br * d.p_radar);
    used_cov_.push_back(T_br.linear() * radar_point_covariance(d.p_radar, matcher_config_.point_noise) *
                        T_br.linear().transpose());
  };
  std::string_view fallback;
  bool all_points = !config_.use_association || !previous_;
  if (!all_points) {
    const Eigen::Isometry3d T_wr_prev = ctx.T_world_body_prev * T_br;
    const Eigen::Isometry3d T_wr_pred = ukf.state().T_world_body() * T_br;
    const Eigen::Isometry3d T_curr_prev = T_wr_pred.inverse() * T_wr_prev;
    const Eigen::Matrix3d R_wb = ukf.state().q_world_body.toRotationMatrix();
    const auto associate = [&](const AssociationConfig& ac) {
      used_body_.clear();
      used_cov_.clear();
      matches_ = associate_scans(*previous_, scan, ac, T_curr_prev).matches;
      for (const auto& m : matches_) use_point(scan.detections[static_cast<std::size_t>(m.current)]);
      return weak_point_set(used_body_, R_wb, config_);
    };
    // A starved association (a sparse hall, a fast turn) leaves the matcher too little to hold the pose: the
    // association again with wider gates, then all the scan's points, and the health report says which and why.
    const WeakPointSet why = associate(association_);
    if (why != WeakPointSet::kNo) {
      bool wider = false;
      if (config_.fallback_gate_scale > 1.0) {
        std::vector<AssociationMatch> first = matches_;
        wider = associate(association_.with_gates_widened(config_.fallback_gate_scale)) == WeakPointSet::kNo;
        if (!wider) matches_ = std::move(first);  // the pairs reported are the paper's gate's
      }
      all_points = !wider;
      fallback = fallback_reason(why, wider);
    }
  }
  if (all_points) {
    used_body_.clear();
    used_cov_.clear();
    for (const auto& d : scan.detections) use_point(d);
  }
  UpdaterResult out = match(ukf, ctx);
  out.fallback = fallback;
  return out;
}

UpdaterResult RegistrationUpdater::match(Ukf& ukf, const ScanContext& ctx) {
  const Eigen::Isometry3d& T_br = ctx.T_body_radar;
  // The map lives in its own frame, which the map-height block lets float against the world's height.
  const ScanMatchResult r = matcher_->match(used_body_, ukf.state().T_map_body(), used_cov_);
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
    return result_of(name(), ukf.update_pose([](const NavState& x) { return x.T_map_body(); }, r.T_world_body, R,
                                             config_.gate_chi2));
  const Eigen::Isometry3d T_rb_used = T_br.inverse();
  const auto h = [&](const NavState& s) -> Eigen::Isometry3d {
    return at_scan_time(s, ctx).T_map_body() * s.T_body_radar() * T_rb_used;
  };
  static constexpr std::array<StateBlock, 3> kCalibration = {StateBlock::kTimeOffset, StateBlock::kExtrinsicRotation,
                                                             StateBlock::kExtrinsicTranslation};
  const std::span<const StateBlock> consider =
      config_.corrects_calibration ? std::span<const StateBlock>{} : std::span<const StateBlock>{kCalibration};
  return result_of(name(), ukf.update_pose(h, r.T_world_body, R, config_.gate_chi2, consider));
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

WeakPointSet weak_point_set(const std::vector<Eigen::Vector3d>& points_body, const Eigen::Matrix3d& R_world_body,
                            const RegistrationConfig& c) {
  if (static_cast<int>(points_body.size()) < c.fallback_min_points) return WeakPointSet::kTooFew;
  if (c.fallback_min_spread_m <= 0.0) return WeakPointSet::kNo;
  if (points_body.size() < 2) return WeakPointSet::kBadlySpread;
  std::vector<Eigen::Vector2d> level;  // the points' world-horizontal positions
  level.reserve(points_body.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points_body) mean += level.emplace_back((R_world_body * p).head<2>());
  mean /= static_cast<double>(level.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : level) cov += (q - mean) * (q - mean).transpose();
  cov /= static_cast<double>(level.size());
  // The smaller eigenvalue of a symmetric 2x2, in closed form.
  const double half_trace = 0.5 * cov.trace(), det = cov.determinant();
  const double minor = half_trace - std::sqrt(std::max(0.0, half_trace * half_trace - det));
  return std::sqrt(std::max(0.0, minor)) < c.fallback_min_spread_m ? WeakPointSet::kBadlySpread : WeakPointSet::kNo;
}

std::string_view fallback_reason(WeakPointSet why, bool wider_gate) {
  switch (why) {
    case WeakPointSet::kNo:
      return {};
    case WeakPointSet::kTooFew:
      return wider_gate ? "too few associated points: wider gate" : "too few associated points: all points";
    case WeakPointSet::kBadlySpread:
      return wider_gate ? "associated points badly spread: wider gate" : "associated points badly spread: all points";
  }
  return {};
}

}  // namespace mrio
