#include "estimator/motion_check.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "estimator/health.hpp"
#include "estimator/time.hpp"

namespace mrio {

std::optional<std::string> MotionCheck::check_inputs(const std::vector<ImuSample>& imu, TimeNs t1) {
  if (config_.max_sway_ratio <= 0.0 || !(trained_sigma_.array() > 0.0).all()) return std::nullopt;
  // The samples are in time order: only those after the last one taken are new.
  auto it = std::upper_bound(imu.begin(), imu.end(), last_imu_, [](TimeNs t, const ImuSample& s) { return t < s.t; });
  for (; it != imu.end() && it->t <= t1; ++it) {
    rates_.emplace_back(it->t, it->gyro.head<2>());
    last_imu_ = it->t;
  }
  const TimeNs span = seconds_to_ns(config_.sway_window_s);
  while (!rates_.empty() && rates_.front().first < last_imu_ - span) rates_.pop_front();
  if (rates_.size() < 2 || rates_.back().first - rates_.front().first < span * 9 / 10) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), sq = Eigen::Vector2d::Zero();
  for (const auto& r : rates_) mean += r.second;
  mean /= static_cast<double>(rates_.size());
  for (const auto& r : rates_) sq += (r.second - mean).cwiseAbs2();
  const Eigen::Vector2d rms = (sq / static_cast<double>(rates_.size())).cwiseSqrt();
  sway_ratio_ = std::sqrt(0.5 * rms.cwiseQuotient(trained_sigma_).squaredNorm());
  if (latched_ || sway_ratio_ <= config_.max_sway_ratio) return std::nullopt;
  latched_ = true;
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "the IMU's roll and pitch rates over the last %.1f s (%.3f, %.3f rad/s RMS) are %.1f times those the "
                "learned model was trained on (%.1f allowed)",
                config_.sway_window_s, rms.x(), rms.y(), sway_ratio_, config_.max_sway_ratio);
  return std::string(buf);
}

int MotionCheck::disagreeing() const {
  return static_cast<int>(std::count(window_.begin(), window_.end(), true));
}

MotionCheckResult MotionCheck::check(const std::optional<BodyVelocityObservation>& o, const EgoVelocityResult& ego,
                                     const Eigen::Isometry3d& T_body_radar, const Eigen::Vector3d& omega_body,
                                     bool standstill) {
  MotionCheckResult out;
  out.result = not_attempted(kName);
  if (!config_.enabled || !o || !ego.valid || ego.inliers < config_.min_inliers || standstill) return out;
  const Eigen::Matrix3d& R = T_body_radar.linear();
  const Eigen::Vector3d v_body = R * ego.v_radar - omega_body.cross(T_body_radar.translation());
  const Eigen::Matrix3d cov_body = R * ego.covariance * R.transpose();
  Eigen::Matrix<double, 3, 3> S = Eigen::Matrix3d::Zero();
  int k = 0;
  for (int i = 0; i < 3; ++i)
    if (o->axes[static_cast<std::size_t>(i)]) S.row(k++) = Eigen::RowVector3d::Unit(i);
  if (k == 0) return out;
  const Eigen::VectorXd d = S.topRows(k) * (o->v_body - v_body);
  const Eigen::MatrixXd C = S.topRows(k) * cov_body * S.topRows(k).transpose() +
                            config_.tolerance_mps * config_.tolerance_mps * Eigen::MatrixXd::Identity(k, k);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(C);
  if (ldlt.info() != Eigen::Success) return out;
  const double nis = d.dot(ldlt.solve(d));
  // The result carries no NIS: the check is not a filter innovation, and its tolerance is loose on purpose, so
  // the health report's consistency test does not apply to it (its counts do).
  out.nis = nis;
  out.result.attempted = true;
  out.result.dof = k;
  out.result.accepted = nis <= chi2_quantile(config_.scan_quantile, k);
  if (!out.result.accepted) out.result.reason = "disagrees";
  window_.push_back(!out.result.accepted);
  while (compared() > config_.window_scans) window_.pop_front();
  if (!latched_ && compared() == config_.window_scans &&
      disagreeing() >= static_cast<int>(std::ceil(config_.mismatch_fraction * config_.window_scans))) {
    latched_ = true;
    out.mismatch = true;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the learned model's velocity disagreed with the Doppler's on %d of the last %d scans (NIS over "
                  "its %.0f%% quantile; %.2f m/s allowed)",
                  disagreeing(), compared(), 100.0 * config_.scan_quantile, config_.tolerance_mps);
    out.reason = buf;
  }
  return out;
}

}  // namespace mrio
