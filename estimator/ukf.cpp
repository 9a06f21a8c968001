#include "estimator/ukf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "estimator/error.hpp"
#include "estimator/geometry.hpp"

namespace mrio {

namespace {

// Pose tangent a [-] b: world position difference, body-frame rotation (the state's attitude convention).
Vector6d pose_minus(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  Vector6d d;
  d.head<3>() = a.translation() - b.translation();
  d.tail<3>() = so3_log(b.linear().transpose() * a.linear());
  return d;
}

Eigen::Isometry3d pose_plus(const Eigen::Isometry3d& a, const Vector6d& d) {
  Eigen::Isometry3d y = a;
  y.translation() += d.head<3>();
  y.linear() = project_to_so3(a.linear() * so3_exp(d.tail<3>()));
  return y;
}

}  // namespace

Ukf::Ukf(const UkfConfig& config, const StateLayout& layout)
    : config_(config), layout_(layout), P_(StateCov::Identity(layout.dim(), layout.dim())) {
  const double n = layout_.dim();
  lambda_ = config_.alpha * config_.alpha * (n + config_.kappa) - n;
  wm0_ = lambda_ / (n + lambda_);
  wc0_ = wm0_ + (1.0 - config_.alpha * config_.alpha + config_.beta);
  wi_ = 1.0 / (2.0 * (n + lambda_));
}

void Ukf::reset(const NavState& x, const StateCov& P) {
  x_ = x;
  P_ = P;
}

int Ukf::active_offset(StateBlock block, const char* caller) const {
  if (!layout_.has(block))
    throw Error(std::string(caller) + ": the state has no " + std::string(block_name(block)) + " block");
  return layout_.offset(block);
}

void Ukf::forget(StateBlock block, double sigma) {
  const int o = active_offset(block, "Ukf::forget"), k = block_size(block);
  if (!(sigma > 0.0) || !std::isfinite(sigma)) throw Error("Ukf::forget: sigma must be finite and > 0");
  P_.middleRows(o, k).setZero();
  P_.middleCols(o, k).setZero();
  P_.block(o, o, k, k).diagonal().setConstant(sigma * sigma);
}

void Ukf::add_variance(StateBlock block, double variance) {
  const int o = active_offset(block, "Ukf::add_variance"), k = block_size(block);
  if (!(variance >= 0.0) || !std::isfinite(variance))
    throw Error("Ukf::add_variance: variance must be finite and >= 0");
  P_.block(o, o, k, k).diagonal().array() += variance;
}

void Ukf::add_shared_variance(int i, int j, double variance) {
  const int n = layout_.dim();
  if (i < 0 || j < 0 || i >= n || j >= n || i == j)
    throw Error("Ukf::add_shared_variance: coordinates must be two distinct ones of the state");
  if (!(variance >= 0.0) || !std::isfinite(variance))
    throw Error("Ukf::add_shared_variance: variance must be finite and >= 0");
  P_(i, i) += variance;
  P_(j, j) += variance;
  P_(i, j) += variance;
  P_(j, i) += variance;
}

std::vector<NavState> Ukf::sigma_points() const {
  const int n = layout_.dim();
  // The decompositions run on plain dynamic matrices: instantiating them for the fixed-capacity StateCov
  // costs far more compile time than the one allocation per call costs at run time.
  const Eigen::MatrixXd S = (n + lambda_) * (0.5 * (P_ + P_.transpose()));
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  StateCov L;
  if (llt.info() == Eigen::Success) {
    L = llt.matrixL();
  } else {
    // Not positive definite through round-off: fall back to the symmetric eigen square root.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
    L = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  std::vector<NavState> pts;
  pts.reserve(static_cast<std::size_t>(2 * n + 1));
  pts.push_back(x_);
  for (int i = 0; i < n; ++i) pts.push_back(boxplus(x_, L.col(i), layout_));
  for (int i = 0; i < n; ++i) pts.push_back(boxplus(x_, -L.col(i), layout_));
  return pts;
}

void Ukf::predict(const std::function<NavState(const NavState&)>& f, const StateCov& Q) {
  std::vector<NavState> pts = sigma_points();
  for (auto& s : pts) s = f(s);
  std::vector<double> wm(pts.size(), wi_);
  wm[0] = wm0_;
  const NavState mean = weighted_mean(pts, wm, pts[0], layout_);
  StateCov P = StateCov::Zero(layout_.dim(), layout_.dim());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const StateVec d = boxminus(pts[i], mean, layout_);
    P += (i == 0 ? wc0_ : wi_) * d * d.transpose();
  }
  x_ = mean;
  P_ = 0.5 * (P + P.transpose()) + Q;
}

UpdateResult Ukf::update_pose(const Eigen::Isometry3d& z, const Matrix6d& R) {
  return update_pose([](const NavState& x) { return x.T_world_body(); }, z, R, config_.gate_chi2);
}

UpdateResult Ukf::update_pose(const std::function<Eigen::Isometry3d(const NavState&)>& h, const Eigen::Isometry3d& z,
                              const Matrix6d& R, double gate, std::span<const StateBlock> consider) {
  UpdateResult r;
  r.dof = 6;
  r.mahalanobis2 = std::numeric_limits<double>::quiet_NaN();
  if (!z.matrix().allFinite() || !R.allFinite()) return r;
  const std::vector<NavState> pts = sigma_points();
  std::vector<Eigen::Isometry3d> zs;
  zs.reserve(pts.size());
  for (const auto& p : pts) zs.push_back(h(p));
  // Manifold mean of the predicted poses (rotation iterated in its tangent space).
  Eigen::Isometry3d z_mean = zs[0];
  for (int iter = 0; iter < 10; ++iter) {
    Vector6d m = Vector6d::Zero();
    for (std::size_t i = 0; i < zs.size(); ++i) m += (i == 0 ? wm0_ : wi_) * pose_minus(zs[i], z_mean);
    z_mean = pose_plus(z_mean, m);
    if (m.tail<3>().norm() < 1e-12) break;
  }
  Matrix6d S = Matrix6d::Zero();
  Eigen::MatrixXd Pxz = Eigen::MatrixXd::Zero(layout_.dim(), 6);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vector6d dz = pose_minus(zs[i], z_mean);
    const StateVec dx = boxminus(pts[i], x_, layout_);
    const double w = i == 0 ? wc0_ : wi_;
    S += w * dz * dz.transpose();
    Pxz += w * dx * dz.transpose();
  }
  S += R;
  return apply_gain(Pxz, S, pose_minus(z, z_mean), gate, consider);
}

UpdateResult Ukf::update_vector(const std::function<Eigen::VectorXd(const NavState&)>& h, const Eigen::VectorXd& z,
                                const Eigen::MatrixXd& R, double gate, std::span<const StateBlock> consider) {
  UpdateResult r;
  r.dof = static_cast<int>(z.size());
  r.mahalanobis2 = std::numeric_limits<double>::quiet_NaN();
  if (!z.allFinite() || !R.allFinite()) return r;
  const std::vector<NavState> pts = sigma_points();
  const int m = static_cast<int>(z.size());
  std::vector<Eigen::VectorXd> zs;
  zs.reserve(pts.size());
  Eigen::VectorXd z_mean = Eigen::VectorXd::Zero(m);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    zs.push_back(h(pts[i]));
    z_mean += (i == 0 ? wm0_ : wi_) * zs.back();
  }
  Eigen::MatrixXd S = R;
  Eigen::MatrixXd Pxz = Eigen::MatrixXd::Zero(layout_.dim(), m);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::VectorXd dz = zs[i] - z_mean;
    const StateVec dx = boxminus(pts[i], x_, layout_);
    const double w = i == 0 ? wc0_ : wi_;
    S += w * dz * dz.transpose();
    Pxz += w * dx * dz.transpose();
  }
  return apply_gain(Pxz, S, z - z_mean, gate, consider);
}

UpdateResult Ukf::apply_gain(const Eigen::MatrixXd& Pxz, const Eigen::MatrixXd& S, const Eigen::VectorXd& y,
                             double gate, std::span<const StateBlock> consider) {
  // Shared tail of every update: gate on the innovation's Mahalanobis distance, then the Kalman gain
  // applied on the manifold (boxplus) and the covariance downdate, kept only if everything is finite.
  UpdateResult r;
  r.dof = static_cast<int>(y.size());
  r.mahalanobis2 = std::numeric_limits<double>::quiet_NaN();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  if (ldlt.info() != Eigen::Success) return r;
  r.mahalanobis2 = y.dot(ldlt.solve(y));
  if (!std::isfinite(r.mahalanobis2)) return r;
  if (r.mahalanobis2 > gate) {
    r.status = UpdateStatus::kGated;
    return r;
  }
  Eigen::MatrixXd K = Pxz * ldlt.solve(Eigen::MatrixXd::Identity(S.rows(), S.cols()));
  bool schmidt = false;
  for (StateBlock b : consider) {
    if (!layout_.has(b)) continue;
    K.middleRows(layout_.offset(b), block_size(b)).setZero();
    schmidt = true;
  }
  const NavState updated = boxplus(x_, StateVec(K * y), layout_);
  // With the optimal gain K Pxz^T = K S K^T; a gain with rows zeroed needs the general form (the consider
  // blocks' own covariance then stays exactly).
  StateCov P = schmidt ? StateCov(P_ - K * Pxz.transpose() - Pxz * K.transpose() + K * S * K.transpose())
                       : StateCov(P_ - K * S * K.transpose());
  P = 0.5 * (P + P.transpose());
  if (!P.allFinite() || !updated.p_world.allFinite()) return r;
  x_ = updated;
  P_ = P;
  r.accepted = true;
  r.status = UpdateStatus::kAccepted;
  return r;
}

}  // namespace mrio
