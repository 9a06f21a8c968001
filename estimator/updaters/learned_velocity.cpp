#include "estimator/updaters/learned_velocity.hpp"

namespace mrio {

UpdaterResult LearnedVelocityUpdater::update(Ukf& ukf, const ScanContext& /*ctx*/) {
  const auto o = model_.velocity_observation();
  if (!o) return not_attempted(name());
  // S picks the observed body axes.
  Eigen::MatrixXd S(0, 3);
  for (int i = 0; i < 3; ++i) {
    if (!o->axes[static_cast<std::size_t>(i)]) continue;
    S.conservativeResize(S.rows() + 1, 3);
    S.row(S.rows() - 1) = Eigen::RowVector3d::Unit(i);
  }
  const Eigen::Index k = S.rows();
  const auto h = [&](const NavState& x) -> Eigen::VectorXd { return S * (x.q_world_body.conjugate() * x.v_world); };
  const double s2 = config_.sigma_mps * config_.sigma_mps;
  // No gate: the model's prediction is never an outlier the way a radar return can be, and a gate would
  // lock out the correction once the filter's velocity had wandered.
  return result_of(name(), ukf.update_vector(h, S * o->v_body, s2 * Eigen::MatrixXd::Identity(k, k),
                                             std::numeric_limits<double>::infinity()));
}

}  // namespace mrio
