#pragma once
/// Unscented Kalman filter on the composite manifold of estimator/state.hpp: sigma points are drawn in the
/// tangent space of the active blocks and applied with boxplus, means of rotations are computed iteratively
/// in the tangent space (never a linear quaternion average). Every update reports its innovation's
/// squared Mahalanobis distance (NIS) and why it was refused.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <span>

#include "estimator/state.hpp"

namespace mrio {

/// Sigma-point spread (scaled unscented transform, Wan & van der Merwe).
struct UkfConfig {
  double alpha = 0.5;        ///< spread of the sigma points
  double beta = 2.0;         ///< prior knowledge of the distribution (2: Gaussian)
  double kappa = 0.0;        ///< secondary scaling
  double gate_chi2 = 22.46;  ///< Mahalanobis gate of a pose update (chi^2, 6 dof, 99.9%)
};

/// How an update ended.
enum class UpdateStatus {
  kAccepted,
  kGated,      ///< the innovation failed its chi^2 gate (state unchanged)
  kNumerical,  ///< non-finite input, innovation covariance not positive definite, or a non-finite result
};

/// Outcome of a measurement update.
struct UpdateResult {
  bool accepted = false;
  UpdateStatus status = UpdateStatus::kNumerical;
  double mahalanobis2 = 0.0;  ///< squared Mahalanobis distance of the innovation (NIS); NaN when not formed
  int dof = 0;                ///< measurement dimension
};

class Ukf {
 public:
  explicit Ukf(const UkfConfig& config = {}, const StateLayout& layout = {});

  /// P is layout().dim() square.
  void reset(const NavState& x, const StateCov& P);
  const NavState& state() const { return x_; }
  const StateCov& covariance() const { return P_; }
  const StateLayout& layout() const { return layout_; }
  /// Forgets what the filter knows about one active block: its cross-covariances become zero and each of its
  /// components gets variance sigma^2. The mean stays; the next measurement of the block sets it (a reset, as
  /// PX4's ekf2 resets a velocity its measurements can no longer pass the gate against).
  void forget(StateBlock block, double sigma);
  /// Adds `variance` to each component of one active block (process noise that is not per second).
  void add_variance(StateBlock block, double variance);
  /// Adds the variance of one noise that moves the tangent coordinates i and j by the same amount (a random walk
  /// they share): P += variance (e_i + e_j)(e_i + e_j)^T.
  void add_shared_variance(int i, int j, double variance);

  /// Propagates every sigma point through f, takes their manifold mean and covariance, and adds Q.
  void predict(const std::function<NavState(const NavState&)>& f, const StateCov& Q);

  /// Updates with a measured pose z = h(x) (6-D tangent: position, then rotation as R_h^T R_z), covariance R.
  /// `consider` names blocks the update takes into account but never corrects (a Schmidt-Kalman update):
  /// their mean and covariance stay, their cross-covariance with the corrected blocks is updated.
  UpdateResult update_pose(const std::function<Eigen::Isometry3d(const NavState&)>& h, const Eigen::Isometry3d& z,
                           const Matrix6d& R, double gate, std::span<const StateBlock> consider = {});
  /// The body pose T_world_body as the measurement, gated at the config's gate_chi2.
  UpdateResult update_pose(const Eigen::Isometry3d& z_T_world_body, const Matrix6d& R);

  /// Updates with a vector measurement z = h(x) + noise (covariance R), gated at chi^2 `gate`.
  UpdateResult update_vector(const std::function<Eigen::VectorXd(const NavState&)>& h, const Eigen::VectorXd& z,
                             const Eigen::MatrixXd& R, double gate, std::span<const StateBlock> consider = {});

 private:
  /// The tangent offset of an active block; throws Error naming `caller` if the layout does not have it.
  int active_offset(StateBlock block, const char* caller) const;
  std::vector<NavState> sigma_points() const;
  UpdateResult apply_gain(const Eigen::MatrixXd& Pxz, const Eigen::MatrixXd& S, const Eigen::VectorXd& y, double gate,
                          std::span<const StateBlock> consider);
  UkfConfig config_;
  StateLayout layout_;
  NavState x_;
  StateCov P_;
  double lambda_ = 0.0;
  double wm0_ = 0.0, wc0_ = 0.0, wi_ = 0.0;
};

}  // namespace mrio
