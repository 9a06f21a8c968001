#pragma once
/// Training samples for the learned motion model, from simulated motion and IMU only (no radar is
/// simulated): a window of body-frame IMU samples ending at t1, the body-frame velocity at t0 (with noise,
/// as the filter would give it), and the body-frame pose increment from t0 to t1 = t0 + interval.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace mrio::motion_train {

struct SampleConfig {
  int window = 20;                   ///< IMU samples per input
  double interval_s = 0.05;          ///< prediction horizon (the radar period)
  double stride_s = 0.01;            ///< one sample every this long
  double velocity_noise_mps = 0.05;  ///< std of the noise on the velocity input
};

/// Row-major float blocks: x is n x window x 6, extra n x 3, y n x 6.
struct Samples {
  int window = 0;
  std::size_t n = 0;
  std::vector<float> x, extra, y;
  void append(const Samples& other);
  /// Sample i's IMU window (window vectors of 6, oldest first) and velocity input, as the estimator takes them.
  std::vector<Eigen::VectorXd> window_of(std::size_t i) const;
  Eigen::Vector3d extra_of(std::size_t i) const;
};

/// Samples of one scenario (its IMU noise model, its seed unless seed is non-zero).
Samples make_samples(const sim::Scenario& scenario, const SampleConfig& config, std::uint64_t seed = 0);

}  // namespace mrio::motion_train
