#pragma once
// A point reflector in an absorber-lined room (sim/phase_calibration.hpp's reflector_room), seen by a still
// radar at the identity pose: where the strongest detection near its range points, frame by frame.
#include <cmath>
#include <vector>

#include "sim/phase_calibration.hpp"
#include "sim/raycaster.hpp"

namespace mrio::test {

/// The unit direction (radar frame) of the strongest detection within 0.3 m of the reflector's range, for each
/// of `frames` frames that has one.
inline std::vector<Eigen::Vector3d> reflector_shots(const RadarConfig& cfg, const sim::RadarSimConfig& radar,
                                                    const Eigen::Vector3f& reflector, int frames) {
  const sim::Scene scene = sim::reflector_room(reflector, 10.0f);
  const sim::RayCaster caster(scene);
  const sim::RadarSimulator simulator(scene, caster, cfg, radar, 5);
  std::vector<Eigen::Vector3d> out;
  for (int f = 0; f < frames; ++f) {
    const sim::RadarFrame fr = simulator.simulate(0, static_cast<std::uint64_t>(f), Eigen::Isometry3d::Identity(),
                                                  Eigen::Vector3d::Zero(), static_cast<std::uint64_t>(f));
    const RadarDetection* best = nullptr;
    for (const RadarDetection& d : fr.scan.detections)
      if (std::fabs(d.p_radar.norm() - reflector.norm()) < 0.3 && (!best || d.snr_db > best->snr_db)) best = &d;
    if (best) out.push_back(best->p_radar.normalized());
  }
  return out;
}

}  // namespace mrio::test
