#include "tools/motion_train/samples.hpp"

#include <algorithm>

#include "estimator/error.hpp"
#include "sim/imu_sim.hpp"
#include "sim/motion.hpp"
#include "sim/rng.hpp"

namespace mrio::motion_train {

void Samples::append(const Samples& o) {
  if (n > 0 && o.window != window) throw Error("samples: windows differ");
  window = o.window;
  n += o.n;
  x.insert(x.end(), o.x.begin(), o.x.end());
  extra.insert(extra.end(), o.extra.begin(), o.extra.end());
  y.insert(y.end(), o.y.begin(), o.y.end());
}

std::vector<Eigen::VectorXd> Samples::window_of(std::size_t i) const {
  std::vector<Eigen::VectorXd> w;
  for (int k = 0; k < window; ++k) {
    Eigen::VectorXd v(6);
    for (int j = 0; j < 6; ++j) v[j] = x[(i * static_cast<std::size_t>(window) + static_cast<std::size_t>(k)) * 6 + j];
    w.push_back(v);
  }
  return w;
}

Eigen::Vector3d Samples::extra_of(std::size_t i) const {
  return Eigen::Vector3d(extra[i * 3], extra[i * 3 + 1], extra[i * 3 + 2]);
}

Samples make_samples(const sim::Scenario& s, const SampleConfig& c, std::uint64_t seed) {
  const std::uint64_t sd = seed ? seed : s.seed;
  const sim::MotionTrajectory motion(s.motion);
  const std::vector<ImuSample> imu = sim::simulate_imu(motion, s.rig.T_body_imu, s.imu, sd, 0);
  const Eigen::Matrix3d R_bi = s.rig.T_body_imu.linear();
  sim::Rng rng(sim::derive_seed(sd, 77));
  Samples out;
  out.window = c.window;
  const double duration = s.duration_s > 0.0 ? std::min(s.duration_s, motion.duration_s()) : motion.duration_s();
  for (double t1 = c.interval_s + c.window * 0.005; t1 <= duration; t1 += c.stride_s) {
    const double t0 = t1 - c.interval_s;
    const TimeNs t1n = seconds_to_ns(t1);
    const auto end =
        std::upper_bound(imu.begin(), imu.end(), t1n, [](TimeNs t, const ImuSample& m) { return t < m.t; });
    if (end - imu.begin() < c.window) continue;
    for (auto it = end - c.window; it != end; ++it) {
      const Eigen::Vector3d g = R_bi * it->gyro, a = R_bi * it->accel;
      for (int k = 0; k < 3; ++k) out.x.push_back(static_cast<float>(g[k]));
      for (int k = 0; k < 3; ++k) out.x.push_back(static_cast<float>(a[k]));
    }
    const sim::MotionState a = motion.state(t0), b = motion.state(t1);
    const Eigen::Matrix3d R0 = a.T_world_body.linear();
    const Eigen::Vector3d v0 = R0.transpose() * a.v_world;
    for (int k = 0; k < 3; ++k) out.extra.push_back(static_cast<float>(v0[k] + rng.normal(c.velocity_noise_mps)));
    const Eigen::Vector3d dp = R0.transpose() * (b.T_world_body.translation() - a.T_world_body.translation());
    const Eigen::AngleAxisd dr(Eigen::Matrix3d(R0.transpose() * b.T_world_body.linear()));
    const Eigen::Vector3d dth = dr.axis() * dr.angle();
    for (int k = 0; k < 3; ++k) out.y.push_back(static_cast<float>(dp[k]));
    for (int k = 0; k < 3; ++k) out.y.push_back(static_cast<float>(dth[k]));
    ++out.n;
  }
  return out;
}

}  // namespace mrio::motion_train
