#include "sim/imu_sim.hpp"

#include <cmath>

#include "sim/rng.hpp"

namespace mrio::sim {

ImuNoise ImuSimConfig::noise_summary() const {
  return {rate_hz, gyroscope_noise_density, gyroscope_random_walk, accelerometer_noise_density,
          accelerometer_random_walk};
}

ImuSample ideal_imu_reading(const MotionState& s, const Eigen::Isometry3d& T_body_imu, double g) {
  const Eigen::Matrix3d R_wb = s.T_world_body.linear();
  const Eigen::Vector3d& r = T_body_imu.translation();  // lever arm in body
  const Eigen::Vector3d& w = s.omega_body;
  // Acceleration of the IMU's point: a + R (alpha x r + w x (w x r)).
  const Eigen::Vector3d a_imu_world = s.a_world + R_wb * (s.alpha_body.cross(r) + w.cross(w.cross(r)));
  const Eigen::Matrix3d R_imu_world = (R_wb * T_body_imu.linear()).transpose();
  ImuSample m;
  m.accel = R_imu_world * (a_imu_world - Eigen::Vector3d(0.0, 0.0, -g));
  m.gyro = T_body_imu.linear().transpose() * w;
  return m;
}

std::vector<ImuSample> simulate_imu(const MotionTrajectory& motion, const Eigen::Isometry3d& T_body_imu,
                                    const ImuSimConfig& c, std::uint64_t seed, TimeNs t_offset) {
  Rng rng_gyro(derive_seed(seed, 101)), rng_accel(derive_seed(seed, 102)), rng_bias(derive_seed(seed, 103)),
      rng_time(derive_seed(seed, 104));
  const double dt = 1.0 / c.rate_hz;
  const int n = static_cast<int>(std::floor(motion.duration_s() * c.rate_hz)) + 1;
  // Discrete-time equivalents of the continuous densities (Kalibr's IMU noise model).
  const double sg = c.gyroscope_noise_density / std::sqrt(dt), sa = c.accelerometer_noise_density / std::sqrt(dt);
  const double bg = c.gyroscope_random_walk * std::sqrt(dt), ba = c.accelerometer_random_walk * std::sqrt(dt);
  Eigen::Vector3d b_g = c.initial_gyro_bias, b_a = c.initial_accel_bias;
  std::vector<ImuSample> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    ImuSample m = ideal_imu_reading(motion.state(t), T_body_imu, c.gravity_mps2);
    TimeNs stamp = t_offset + static_cast<TimeNs>(std::llround(t * 1e9));
    if (c.noise) {
      for (int k = 0; k < 3; ++k) {
        m.gyro[k] += b_g[k] + rng_gyro.normal(sg);
        m.accel[k] += b_a[k] + rng_accel.normal(sa);
      }
      for (int k = 0; k < 3; ++k) {
        b_g[k] += rng_bias.normal(bg);
        b_a[k] += rng_bias.normal(ba);
      }
      if (c.timestamp_jitter_s > 0.0)
        stamp += static_cast<TimeNs>(std::llround(rng_time.normal(c.timestamp_jitter_s) * 1e9));
    }
    if (!out.empty() && stamp <= out.back().t) stamp = out.back().t + 1;  // jitter never reorders samples
    m.t = stamp;
    out.push_back(m);
  }
  return out;
}

}  // namespace mrio::sim
