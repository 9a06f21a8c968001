#include "estimator/updaters/standstill.hpp"

#include <cmath>

#include "estimator/motion_model.hpp"

namespace mrio {

bool shows_standstill(const RadarScan& scan, const StandstillConfig& c) {
  int n = 0, still = 0;
  for (const auto& d : scan.detections) {
    if (d.snr_db < c.min_snr_db) continue;
    ++n;
    if (std::abs(d.doppler_mps) <= c.max_doppler_mps) ++still;
  }
  return n >= c.min_points && still >= c.min_fraction * n;
}

namespace {

double heading_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

double heading_change_rate(const Eigen::Quaterniond& q_start, const Eigen::Quaterniond& q_end, TimeNs t0, TimeNs t1) {
  return std::remainder(heading_of(q_end) - heading_of(q_start), 2.0 * M_PI) / ns_to_seconds(t1 - t0);
}

// The yaw rate an interval shows for the state x, whose attitude is the interval's start (x_at_end false: the
// detector, before the prediction) or its end (true: the update, after it). With the samples, the heading's rate;
// without them, the mean rate about world-vertical.
double interval_yaw_rate(const NavState& x, bool x_at_end, const Eigen::Vector3d& mean_gyro,
                         const std::vector<BodyImu>* samples, TimeNs t0, TimeNs t1) {
  if (!samples || t1 <= t0) return (x.q_world_body * (mean_gyro - x.b_g)).z();
  if (!x_at_end) return heading_rate(x.q_world_body, x.b_g, *samples, t0, t1);
  const Eigen::Quaterniond turn = integrate_gyro(Eigen::Quaterniond::Identity(), x.b_g, *samples, t0, t1);
  return heading_change_rate(x.q_world_body * turn.conjugate(), x.q_world_body, t0, t1);
}

}  // namespace

double heading_rate(const Eigen::Quaterniond& q_start, const Eigen::Vector3d& b_g, const std::vector<BodyImu>& imu,
                    TimeNs t0, TimeNs t1) {
  if (t1 <= t0) return 0.0;
  return heading_change_rate(q_start, integrate_gyro(q_start, b_g, imu, t0, t1), t0, t1);
}

Stillness StandstillUpdater::classify(const RadarScan& scan, const ImuMean& imu, const NavState& x, double g,
                                      const std::vector<BodyImu>* samples, TimeNs t0, TimeNs t1) const {
  if (!config_.enabled || imu.n == 0) return Stillness::kMoving;
  const Eigen::Vector3d a_world = x.q_world_body * (imu.accel - x.b_a) - Eigen::Vector3d(0.0, 0.0, g);
  if (a_world.head<2>().norm() > config_.max_horizontal_accel_mps2 || !shows_standstill(scan, config_))
    return Stillness::kMoving;
  const double yaw_rate = interval_yaw_rate(x, false, imu.gyro, samples, t0, t1);
  if (std::abs(yaw_rate) <= config_.max_yaw_rate_radps) return Stillness::kStandstill;
  return config_.turn_in_place ? Stillness::kTurningInPlace : Stillness::kMoving;
}

UpdaterResult StandstillUpdater::update(Ukf& ukf, const ScanContext& ctx) {
  if (!ctx.standstill && !ctx.turning_in_place) return not_attempted(name());
  const StandstillConfig& c = config_;
  const auto hv = [](const NavState& x) -> Eigen::VectorXd { return x.v_world; };
  const double sv2 = c.velocity_sigma_mps * c.velocity_sigma_mps;
  // A turn in place reports under its own name, so that the health report and the poses tell it from standstill.
  UpdaterResult r = result_of(ctx.standstill ? name() : std::string_view("turn_in_place"),
                              ukf.update_vector(hv, Eigen::VectorXd(Eigen::Vector3d::Zero()),
                                                        Eigen::MatrixXd(sv2 * Eigen::Matrix3d::Identity()),
                                                        c.gate_chi2));
  if (!r.accepted || !ctx.standstill || ctx.imu_mean.duration_s <= 0.0) return r;
  // At standstill the heading does not turn: its rate over the interval is the bias seen through the attitude.
  // The state is at t1: the attitude at t0 is its own, turned back through the interval's samples.
  const auto hw = [&](const NavState& x) -> Eigen::VectorXd {
    return Eigen::VectorXd::Constant(1, interval_yaw_rate(x, true, ctx.imu_mean.gyro, ctx.imu, ctx.t0, ctx.t1));
  };
  const double sg = gyro_noise_density_;
  const double sw2 = sg * sg / ctx.imu_mean.duration_s + c.yaw_rate_sigma_radps * c.yaw_rate_sigma_radps;
  const UpdateResult w =
      ukf.update_vector(hw, Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Constant(1, 1, sw2), c.gate_chi2);
  if (std::isfinite(w.mahalanobis2)) {
    r.nis += w.mahalanobis2;
    r.dof += w.dof;
  }
  return r;
}

}  // namespace mrio
