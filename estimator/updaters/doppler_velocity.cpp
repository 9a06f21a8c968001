#include "estimator/updaters/doppler_velocity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrio {

UpdaterResult DopplerVelocityUpdater::update(Ukf& ukf, const ScanContext& ctx) {
  const EgoVelocityResult ev = ctx.ego ? *ctx.ego : estimate_ego_velocity(*ctx.scan, config_.ego, ctx.scan->frame);
  if (!ev.valid) return refused(name(), "no estimate");
  // The body rate at the scan's time (not the newest buffered sample, which can be later).
  const Eigen::Vector3d gyro = ctx.imu_now.gyro;
  const bool vertical = config_.vertical_scale > 0.0;
  const auto h = [&](const NavState& s) -> Eigen::VectorXd {
    const NavState x = at_scan_time(s, ctx);
    const Eigen::Vector3d w = gyro - x.b_g;
    const Eigen::Vector3d v =
        x.q_body_radar.conjugate() * (x.q_world_body.conjugate() * x.v_world + w.cross(x.p_body_radar));
    return vertical ? Eigen::VectorXd(v) : Eigen::VectorXd(v.head<2>());
  };
  Eigen::Matrix3d R3 = config_.covariance_scale * ev.covariance;
  const double s = std::sqrt(std::max(config_.vertical_scale, 1.0));
  R3.row(2) *= s;
  R3.col(2) *= s;
  if (config_.shared_quantisation && ev.bin_mps > 0.0 && ev.distinct_bins > 0)
    R3.diagonal().array() += ev.bin_mps * ev.bin_mps / 12.0 / ev.distinct_bins;
  const Eigen::MatrixXd R = vertical ? Eigen::MatrixXd(R3) : Eigen::MatrixXd(R3.topLeftCorner<2, 2>());
  const Eigen::VectorXd z = vertical ? Eigen::VectorXd(ev.v_radar) : Eigen::VectorXd(ev.v_radar.head<2>());
  const double gate = vertical ? config_.gate_chi2 + 2.45 : config_.gate_chi2;  // 3 vs 2 dof
  // A reset forgets the velocity and takes this fit ungated; it waits for a fit strong enough to trust.
  const bool locked_out = config_.reset_after_gated > 0 && gated_in_a_row_ >= config_.reset_after_gated;
  const bool reset = (reset_requested_ || locked_out) && ev.inliers >= config_.reset_min_inliers;
  if (reset) ukf.forget(StateBlock::kVelocity, config_.reset_sigma_mps);
  UpdaterResult r =
      result_of(name(), ukf.update_vector(h, z, R, reset ? std::numeric_limits<double>::infinity() : gate));
  if (reset) {
    r.fallback = reset_requested_ ? "velocity reset: the motion model was retired"
                                  : "velocity reset: the gate had refused it too often in a row";
    reset_requested_ = false;
  }
  if (r.accepted)
    gated_in_a_row_ = 0;
  else if (r.reason == "gated")
    ++gated_in_a_row_;
  return r;
}

}  // namespace mrio
