#include "sim/baro_sim.hpp"

#include <cmath>

#include "estimator/updaters/baro.hpp"
#include "sim/rng.hpp"

namespace mrio::sim {

std::vector<BaroSample> simulate_baro(const MotionTrajectory& motion, const BaroSimConfig& c, std::uint64_t seed,
                                      TimeNs t_offset) {
  Rng noise(derive_seed(seed, 105)), drift(derive_seed(seed, 106));
  const double dt = 1.0 / c.rate_hz;
  const int n = static_cast<int>(std::floor(motion.duration_s() * c.rate_hz)) + 1;
  const double step = c.drift_random_walk * std::sqrt(dt);
  double walk = 0.0;
  std::vector<BaroSample> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const double h = motion.state(t).T_world_body.translation().z() + c.drift_rate_mps * t + walk;
    double p = pressure_at_height_pa(h + noise.normal(c.noise_m), c.reference_pa);
    if (c.resolution_pa > 0.0) p = c.resolution_pa * std::round(p / c.resolution_pa);
    out.push_back(BaroSample{t_offset + static_cast<TimeNs>(std::llround(t * 1e9)), p});
    walk += drift.normal(step);
  }
  return out;
}

}  // namespace mrio::sim
