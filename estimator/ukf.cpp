#include "estimator/ukf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "estimator/geometry.hpp"

namespace mrio {

Eigen::Isometry3d NavState::T_world_body() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q_world_body.toRotationMatrix();
  T.translation() = p_world;
  return T;
}

NavState boxplus(const NavState& x, const StateVec& d) {
  NavState y;
  y.p_world = x.p_world + d.segment<3>(0);
  y.q_world_body = (x.q_world_body * Eigen::Quaterniond(so3_exp(d.segment<3>(3)))).normalized();
  y.v_world = x.v_world + d.segment<3>(6);
  y.b_g = x.b_g + d.segment<3>(9);
  return y;
}

StateVec boxminus(const NavState& a, const NavState& b) {
  StateVec d;
  d.segment<3>(0) = a.p_world - b.p_world;
  d.segment<3>(3) = so3_log((b.q_world_body.conjugate() * a.q_world_body).toRotationMatrix());
  d.segment<3>(6) = a.v_world - b.v_world;
  d.segment<3>(9) = a.b_g - b.b_g;
  return d;
}

NavState weighted_mean(const std::vector<NavState>& xs, const std::vector<double>& w, const NavState& start) {
  NavState m = start;
  for (int iter = 0; iter < 10; ++iter) {
    StateVec mean = StateVec::Zero();
    for (std::size_t i = 0; i < xs.size(); ++i) mean += w[i] * boxminus(xs[i], m);
    m = boxplus(m, mean);
    if (mean.segment<3>(3).norm() < 1e-12) break;
  }
  return m;
}

Ukf::Ukf(const UkfConfig& config) : config_(config) {
  const double n = kStateDim;
  lambda_ = config_.alpha * config_.alpha * (n + config_.kappa) - n;
  wm0_ = lambda_ / (n + lambda_);
  wc0_ = wm0_ + (1.0 - config_.alpha * config_.alpha + config_.beta);
  wi_ = 1.0 / (2.0 * (n + lambda_));
}

void Ukf::reset(const NavState& x, const StateCov& P) {
  x_ = x;
  P_ = P;
}

std::vector<NavState> Ukf::sigma_points() const {
  const StateCov S = (kStateDim + lambda_) * (0.5 * (P_ + P_.transpose()));
  Eigen::LLT<StateCov> llt(S);
  StateCov L;
  if (llt.info() == Eigen::Success) {
    L = llt.matrixL();
  } else {
    // Not positive definite through round-off: fall back to the symmetric eigen square root.
    Eigen::SelfAdjointEigenSolver<StateCov> es(S);
    L = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  std::vector<NavState> pts;
  pts.reserve(2 * kStateDim + 1);
  pts.push_back(x_);
  for (int i = 0; i < kStateDim; ++i) pts.push_back(boxplus(x_, L.col(i)));
  for (int i = 0; i < kStateDim; ++i) pts.push_back(boxplus(x_, -L.col(i)));
  return pts;
}

void Ukf::predict(const std::function<NavState(const NavState&)>& f, const StateCov& Q) {
  std::vector<NavState> pts = sigma_points();
  for (auto& s : pts) s = f(s);
  std::vector<double> wm(pts.size(), wi_);
  wm[0] = wm0_;
  const NavState mean = weighted_mean(pts, wm, pts[0]);
  StateCov P = StateCov::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const StateVec d = boxminus(pts[i], mean);
    P += (i == 0 ? wc0_ : wi_) * d * d.transpose();
  }
  x_ = mean;
  P_ = 0.5 * (P + P.transpose()) + Q;
}

UpdateResult Ukf::update_pose(const Eigen::Isometry3d& z, const Matrix6d& R) {
  UpdateResult r;
  if (!z.matrix().allFinite() || !R.allFinite()) return r;
  const std::vector<NavState> pts = sigma_points();
  // Measurement of each sigma point: its pose; innovations in the same tangent convention as boxminus.
  NavState z_state;
  z_state.p_world = z.translation();
  z_state.q_world_body = Eigen::Quaterniond(z.linear()).normalized();
  std::vector<double> wm(pts.size(), wi_);
  wm[0] = wm0_;
  NavState z_mean = weighted_mean(pts, wm, pts[0]);  // the pose part of the predicted measurement
  Matrix6d S = Matrix6d::Zero();
  Eigen::Matrix<double, kStateDim, 6> Pxz = Eigen::Matrix<double, kStateDim, 6>::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const StateVec dz_full = boxminus(pts[i], z_mean);
    const Vector6d dz = dz_full.head<6>();
    const StateVec dx = boxminus(pts[i], x_);
    const double w = i == 0 ? wc0_ : wi_;
    S += w * dz * dz.transpose();
    Pxz += w * dx * dz.transpose();
  }
  S += R;
  return apply_gain(Pxz, S, boxminus(z_state, z_mean).head<6>(), config_.gate_chi2);
}

UpdateResult Ukf::update_vector(const std::function<Eigen::VectorXd(const NavState&)>& h, const Eigen::VectorXd& z,
                                const Eigen::MatrixXd& R, double gate) {
  UpdateResult r;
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
  Eigen::MatrixXd Pxz = Eigen::MatrixXd::Zero(kStateDim, m);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::VectorXd dz = zs[i] - z_mean;
    const StateVec dx = boxminus(pts[i], x_);
    const double w = i == 0 ? wc0_ : wi_;
    S += w * dz * dz.transpose();
    Pxz += w * dx * dz.transpose();
  }
  return apply_gain(Pxz, S, z - z_mean, gate);
}

UpdateResult Ukf::apply_gain(const Eigen::MatrixXd& Pxz, const Eigen::MatrixXd& S, const Eigen::VectorXd& y,
                             double gate) {
  // Shared tail of every update: gate on the innovation's Mahalanobis distance, then the Kalman gain
  // applied on the manifold (boxplus) and the covariance downdate, kept only if everything is finite.
  UpdateResult r;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  if (ldlt.info() != Eigen::Success) return r;
  r.mahalanobis2 = y.dot(ldlt.solve(y));
  if (!std::isfinite(r.mahalanobis2) || r.mahalanobis2 > gate) return r;
  const Eigen::MatrixXd K = Pxz * ldlt.solve(Eigen::MatrixXd::Identity(S.rows(), S.cols()));
  const NavState updated = boxplus(x_, StateVec(K * y));
  StateCov P = P_ - K * S * K.transpose();
  P = 0.5 * (P + P.transpose());
  if (!P.allFinite() || !updated.p_world.allFinite()) return r;
  x_ = updated;
  P_ = P;
  r.accepted = true;
  return r;
}

}  // namespace mrio
