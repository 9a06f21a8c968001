#pragma once
/// Barometer simulation: the static pressure at the body's height by the standard atmosphere, with white
/// noise, the sensor's resolution, and a slow drift of the room's pressure (weather, ventilation), from its
/// own seeded random stream. The defaults are the handheld bag's barometer (../shared/data/real): 51 Hz, 1 Pa
/// steps, 0.92 m (11 Pa) of white noise per sample.

#include <cstdint>
#include <vector>

#include "estimator/types.hpp"
#include "sim/motion.hpp"

namespace mrio::sim {

struct BaroSimConfig {
  bool enabled = false;              ///< a scenario has a barometer only when it says so
  double rate_hz = 51.0;             ///< [Hz]
  double noise_m = 0.92;             ///< white noise of one sample, as height [m]
  double resolution_pa = 1.0;        ///< the reading's step (0: none) [Pa]
  double drift_rate_mps = 0.0;       ///< steady drift of the barometric height (weather) [m/s]
  double drift_random_walk = 0.005;  ///< random walk of the barometric height [m/sqrt(s)]
  double reference_pa = 101325.0;    ///< pressure at world height 0 [Pa]
};

/// Samples the barometer (at the body origin) over the motion's duration; times are t_offset + t.
std::vector<BaroSample> simulate_baro(const MotionTrajectory& motion, const BaroSimConfig& config, std::uint64_t seed,
                                      TimeNs t_offset);

}  // namespace mrio::sim
