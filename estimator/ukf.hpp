#pragma once
/// Unscented Kalman filter on the manifold of Milli-RIO's state x = [p, q, v, b_g]: sigma points are
/// drawn in the 12-D tangent space and applied with boxplus (rotation perturbed by exp of its 3-D part),
/// means of rotations are computed iteratively in the tangent space (never a linear quaternion average).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>

namespace mrio {

/// The filter state: body pose in world, world velocity, gyro bias.
struct NavState {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();                 ///< [m]
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();  ///< body -> world
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();                 ///< [m/s]
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();                     ///< gyro bias, body frame [rad/s]
  Eigen::Isometry3d T_world_body() const;
};

constexpr int kStateDim = 12;  ///< tangent dimension: dp, dtheta, dv, db_g
using StateVec = Eigen::Matrix<double, kStateDim, 1>;
using StateCov = Eigen::Matrix<double, kStateDim, kStateDim>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// x [+] d: p + dp, q exp(dtheta) (body-frame perturbation), v + dv, b + db.
NavState boxplus(const NavState& x, const StateVec& d);
/// a [-] b: the d with b [+] d = a.
StateVec boxminus(const NavState& a, const NavState& b);

/// Sigma-point spread (scaled unscented transform, Wan & van der Merwe).
struct UkfConfig {
  double alpha = 0.5;        ///< spread of the sigma points
  double beta = 2.0;         ///< prior knowledge of the distribution (2: Gaussian)
  double kappa = 0.0;        ///< secondary scaling
  double gate_chi2 = 22.46;  ///< Mahalanobis gate of a pose update (chi^2, 6 dof, 99.9%)
};

/// Outcome of a measurement update.
struct UpdateResult {
  bool accepted = false;
  double mahalanobis2 = 0.0;  ///< squared Mahalanobis distance of the innovation
};

class Ukf {
 public:
  explicit Ukf(const UkfConfig& config = {});

  void reset(const NavState& x, const StateCov& P);
  const NavState& state() const { return x_; }
  const StateCov& covariance() const { return P_; }

  /// Propagates every sigma point through f, takes their manifold mean and covariance, and adds Q.
  void predict(const std::function<NavState(const NavState&)>& f, const StateCov& Q);

  /// Updates with a measured body pose T_world_body (6-D: position, then rotation in the body tangent
  /// space) with covariance R; rejected (state unchanged) when the innovation fails the chi^2 gate or
  /// anything is non-finite.
  UpdateResult update_pose(const Eigen::Isometry3d& z_T_world_body, const Matrix6d& R);

  /// Updates with a vector measurement z = h(x) + noise (covariance R), gated at chi^2 `gate`.
  UpdateResult update_vector(const std::function<Eigen::VectorXd(const NavState&)>& h, const Eigen::VectorXd& z,
                             const Eigen::MatrixXd& R, double gate);

 private:
  std::vector<NavState> sigma_points() const;
  UpdateResult apply_gain(const Eigen::MatrixXd& Pxz, const Eigen::MatrixXd& S, const Eigen::VectorXd& y, double gate);
  UkfConfig config_;
  NavState x_;
  StateCov P_ = StateCov::Identity();
  double lambda_ = 0.0;
  double wm0_ = 0.0, wc0_ = 0.0, wi_ = 0.0;
};

/// Manifold mean of weighted states (rotation by iterating in the tangent space of the current estimate).
NavState weighted_mean(const std::vector<NavState>& xs, const std::vector<double>& w, const NavState& start);

}  // namespace mrio
