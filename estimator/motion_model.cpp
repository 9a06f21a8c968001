#include "estimator/motion_model.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "estimator/geometry.hpp"

namespace mrio {

namespace {

// Visits the IMU samples covering [t0, t1] as (sample, dt) pieces; the sample in force at t0 is the last
// one at or before it (or the first one).
template <typename F>
void for_each_piece(const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1, F&& f) {
  if (imu.empty() || t1 <= t0) return;
  auto it = std::upper_bound(imu.begin(), imu.end(), t0, [](TimeNs t, const BodyImu& s) { return t < s.t; });
  std::size_t k = it == imu.begin() ? 0 : static_cast<std::size_t>(it - imu.begin()) - 1;
  TimeNs t = t0;
  while (t < t1) {
    const TimeNs next = (k + 1 < imu.size()) ? std::min(imu[k + 1].t, t1) : t1;
    if (next > t) f(imu[k], ns_to_seconds(next - t));
    t = next;
    if (k + 1 < imu.size() && imu[k + 1].t <= t) ++k;
  }
}

// The pieces' rotation increments exp((omega_k - b_g) dt_k) over [t0, t1], in for_each_piece's order. Every
// sigma point of a prediction integrates the same samples, and those that leave the mean's gyro bias alone (the
// square root's columns past the bias block) share its b_g, and each sigma point's rotation is integrated twice
// (the motion model's, the propagator's velocity): each distinct input is computed once and kept (a few per
// thread). The key is the input itself (b_g and every piece's gyro and dt, compared exactly), so a kept entry is
// the same bytes as computing it again.
const std::vector<Eigen::Quaterniond>& gyro_increments(const Eigen::Vector3d& b_g, const std::vector<BodyImu>& imu,
                                                       TimeNs t0, TimeNs t1) {
  struct Entry {
    Eigen::Vector3d b_g = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    std::vector<Eigen::Vector4d> pieces;  // gyro, dt
    std::vector<Eigen::Quaterniond> increments;
  };
  constexpr std::size_t kKept = 4;
  thread_local std::array<Entry, kKept> kept;
  thread_local std::size_t next = 0;
  thread_local std::vector<Eigen::Vector4d> pieces;
  pieces.clear();
  for_each_piece(imu, t0, t1,
                 [&](const BodyImu& s, double dt) { pieces.emplace_back(s.gyro.x(), s.gyro.y(), s.gyro.z(), dt); });
  for (const Entry& e : kept)
    if (e.b_g == b_g && e.pieces == pieces) return e.increments;
  Entry& e = kept[next];
  next = (next + 1) % kKept;
  e.b_g = b_g;
  e.pieces = pieces;
  e.increments.clear();
  for (const Eigen::Vector4d& piece : pieces)
    e.increments.emplace_back(so3_exp((Eigen::Vector3d(piece.head<3>()) - b_g) * piece.w()));
  return e.increments;
}

}  // namespace

Eigen::Quaterniond integrate_gyro(const Eigen::Quaterniond& q, const Eigen::Vector3d& b_g,
                                  const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) {
  Eigen::Quaterniond out = q;
  for (const Eigen::Quaterniond& d : gyro_increments(b_g, imu, t0, t1)) out = out * d;
  return out.normalized();
}

const BodyImu& sample_in_force(const std::vector<BodyImu>& imu, TimeNs t) {
  auto it = std::upper_bound(imu.begin(), imu.end(), t, [](TimeNs x, const BodyImu& s) { return x < s.t; });
  return it == imu.begin() ? imu.front() : *(it - 1);
}

Eigen::Vector3d lever_arm_velocity(const std::vector<BodyImu>& imu, TimeNs t, const Eigen::Vector3d& b_g,
                                   const Eigen::Vector3d& r_body) {
  if (imu.empty() || r_body.isZero()) return Eigen::Vector3d::Zero();
  return (sample_in_force(imu, t).gyro - b_g).cross(r_body);
}

Eigen::Vector3d integrate_velocity(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1,
                                   double gravity_mps2, const Eigen::Vector3d& imu_lever_body) {
  Eigen::Vector3d v = x.v_world + x.q_world_body * lever_arm_velocity(imu, t0, x.b_g, imu_lever_body);
  Eigen::Quaterniond q = x.q_world_body;
  const Eigen::Vector3d g(0.0, 0.0, -gravity_mps2);
  const std::vector<Eigen::Quaterniond>& d = gyro_increments(x.b_g, imu, t0, t1);
  std::size_t k = 0;
  for_each_piece(imu, t0, t1, [&](const BodyImu& s, double dt) {
    v += (q * (s.accel - x.b_a) + g) * dt;
    q = (q * d[k++]).normalized();
  });
  return v - q * lever_arm_velocity(imu, t1, x.b_g, imu_lever_body);
}

NavState ConstantVelocityModel::propagate(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0,
                                          TimeNs t1) const {
  NavState y = x;
  y.q_world_body = integrate_gyro(x.q_world_body, x.b_g, imu, t0, t1);
  y.p_world = x.p_world + x.v_world * ns_to_seconds(t1 - t0);
  return y;
}

NavState ImuIntegrationModel::propagate(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0,
                                        TimeNs t1) const {
  // The IMU's point integrates (see integrate_velocity); the body origin is taken back out at t1.
  NavState y = x;
  y.p_world += x.q_world_body * lever_;
  y.v_world += x.q_world_body * lever_arm_velocity(imu, t0, x.b_g, lever_);
  const Eigen::Vector3d g(0.0, 0.0, -g_);
  const std::vector<Eigen::Quaterniond>& d = gyro_increments(x.b_g, imu, t0, t1);
  std::size_t k = 0;
  for_each_piece(imu, t0, t1, [&](const BodyImu& s, double dt) {
    const Eigen::Vector3d a = y.q_world_body * (s.accel - x.b_a) + g;
    y.p_world += y.v_world * dt + 0.5 * a * dt * dt;
    y.v_world += a * dt;
    y.q_world_body = (y.q_world_body * d[k++]).normalized();
  });
  y.p_world -= y.q_world_body * lever_;
  y.v_world -= y.q_world_body * lever_arm_velocity(imu, t1, x.b_g, lever_);
  return y;
}

}  // namespace mrio
