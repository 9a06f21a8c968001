#include "estimator/motion_model.hpp"

#include <algorithm>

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

}  // namespace

Eigen::Quaterniond integrate_gyro(const Eigen::Quaterniond& q, const Eigen::Vector3d& b_g,
                                  const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) {
  Eigen::Quaterniond out = q;
  for_each_piece(imu, t0, t1,
                 [&](const BodyImu& s, double dt) { out = out * Eigen::Quaterniond(so3_exp((s.gyro - b_g) * dt)); });
  return out.normalized();
}

Eigen::Vector3d integrate_velocity(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1,
                                   double gravity_mps2) {
  Eigen::Vector3d v = x.v_world;
  Eigen::Quaterniond q = x.q_world_body;
  const Eigen::Vector3d g(0.0, 0.0, -gravity_mps2);
  for_each_piece(imu, t0, t1, [&](const BodyImu& s, double dt) {
    v += (q * (s.accel - x.b_a) + g) * dt;
    q = (q * Eigen::Quaterniond(so3_exp((s.gyro - x.b_g) * dt))).normalized();
  });
  return v;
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
  NavState y = x;
  const Eigen::Vector3d g(0.0, 0.0, -g_);
  for_each_piece(imu, t0, t1, [&](const BodyImu& s, double dt) {
    const Eigen::Vector3d a = y.q_world_body * (s.accel - x.b_a) + g;
    y.p_world += y.v_world * dt + 0.5 * a * dt * dt;
    y.v_world += a * dt;
    y.q_world_body = (y.q_world_body * Eigen::Quaterniond(so3_exp((s.gyro - x.b_g) * dt))).normalized();
  });
  return y;
}

}  // namespace mrio
