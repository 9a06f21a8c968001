#include "estimator/updaters/gravity.hpp"

#include "estimator/geometry.hpp"

namespace mrio {

UpdaterResult GravityUpdater::update(Ukf& ukf, const ScanContext& ctx) {
  if (ctx.imu_mean.n == 0) return not_attempted(name());
  const double g = ctx.gravity_mps2;
  // The centripetal term takes the gyro bias at its mean: through it a lateral specific force of
  // 0.003 m/s^2 (a 0.02 deg roll error) would read as 0.0075 rad/s of yaw-rate bias at 0.4 m/s.
  const Eigen::Vector3d w_true = ctx.imu_mean.gyro - ukf.state().b_g;
  // The platform's own acceleration: in the body frame a = dv_body/dt + omega x v_body; the first term from the
  // filter's velocities (lagged by half its window, so it also widens the noise), the second from the state.
  Eigen::Vector3d dv_body = Eigen::Vector3d::Zero();
  double s2 = config_.sigma_mps2 * config_.sigma_mps2;
  if (config_.acceleration_window_s > 0.0 && ctx.velocity_rate_body) {
    if (config_.compensate_acceleration || (config_.compensate_riding && ctx.rides_on_floor))
      dv_body = *ctx.velocity_rate_body;
    const double widen = config_.acceleration_share * ctx.velocity_rate_body->norm();
    s2 += widen * widen;
  }
  // The measurement is the interval's mean specific force, so gravity is seen at the interval's middle: half
  // the interval's turn before t1, where the state is. Taken at t1, a body that rolls or pitches at omega reads
  // a tilt of omega dt / 2 (1 deg at 20 Hz and 0.7 rad/s), and through the attitude's correlation with the
  // extrinsic the Doppler then turns it into mount pitch (4 deg on the tilting figure-eight; docs/filter.md).
  const Eigen::Quaterniond back(so3_exp(-0.5 * ctx.imu_mean.duration_s * w_true));
  const auto h = [&](const NavState& x) -> Eigen::VectorXd {
    const Eigen::Quaterniond q_mid = x.q_world_body * back;
    const Eigen::Vector3d v_body = q_mid.conjugate() * x.v_world;
    return Eigen::Vector3d(q_mid.conjugate() * Eigen::Vector3d(0.0, 0.0, g) + dv_body + w_true.cross(v_body) + x.b_a);
  };
  return result_of(name(), ukf.update_vector(h, Eigen::VectorXd(ctx.imu_mean.accel),
                                             Eigen::MatrixXd(s2 * Eigen::Matrix3d::Identity()), config_.gate_chi2));
}

}  // namespace mrio
