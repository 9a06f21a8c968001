#pragma once
/// IMU simulation: exact specific force and angular rate of the IMU mounted on a moving body, plus
/// Kalibr-style white noise and bias random walks, from its own seeded random stream.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/types.hpp"
#include "sim/motion.hpp"

namespace mrio::sim {

/// IMU model; the noise densities default to a low-cost MEMS part (a few times an ADIS16448).
struct ImuSimConfig {
  double rate_hz = 200.0;                                                      ///< [Hz]
  double gyroscope_noise_density = 5.0e-4;                                     ///< [rad/s/sqrt(Hz)]
  double gyroscope_random_walk = 4.0e-5;                                       ///< [rad/s^2/sqrt(Hz)]
  double accelerometer_noise_density = 4.0e-3;                                 ///< [m/s^2/sqrt(Hz)]
  double accelerometer_random_walk = 6.0e-3;                                   ///< [m/s^3/sqrt(Hz)]
  Eigen::Vector3d initial_gyro_bias = Eigen::Vector3d(0.002, -0.003, 0.0015);  ///< [rad/s]
  Eigen::Vector3d initial_accel_bias = Eigen::Vector3d(0.03, -0.02, 0.05);     ///< [m/s^2]
  double timestamp_jitter_s = 0.0;                                             ///< std of the stamp error [s]
  double gravity_mps2 = 9.81;                                                  ///< |g| [m/s^2], along world -z
  bool noise = true;                                                           ///< false: exact readings (tests)

  /// The dataset.yaml noise block of this model.
  ImuNoise noise_summary() const;
};

/// Exact (noise-free) IMU reading of an IMU at T_body_imu on a body in state s.
ImuSample ideal_imu_reading(const MotionState& s, const Eigen::Isometry3d& T_body_imu, double gravity_mps2);

/// Samples the IMU over [t0_s, t1_s] of the motion; times are t_offset + t.
std::vector<ImuSample> simulate_imu(const MotionTrajectory& motion, const Eigen::Isometry3d& T_body_imu,
                                    const ImuSimConfig& config, std::uint64_t seed, TimeNs t_offset);

}  // namespace mrio::sim
