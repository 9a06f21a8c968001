#pragma once
/// Gravity: the interval's mean specific force, modelled as gravity seen in the body, plus the centripetal
/// term omega x v, plus the accelerometer bias. Roll and pitch stay tied to gravity (radar alone observes
/// them weakly, and every degree of tilt lifts points 9 cm at 5 m). Longitudinal acceleration is left as
/// noise.

#include "estimator/updaters/updater.hpp"

namespace mrio {

struct GravityUpdateConfig {
  bool enabled = true;
  double sigma_mps2 = 0.3;   ///< unmodelled acceleration in the measurement [m/s^2]
  double gate_chi2 = 16.27;  ///< chi^2, 3 dof, 99.9%
};

class GravityUpdater : public Updater {
 public:
  explicit GravityUpdater(const GravityUpdateConfig& config) : config_(config) {}
  std::string_view name() const override { return "gravity"; }
  UpdaterResult update(Ukf& ukf, const ScanContext& ctx) override;

 private:
  GravityUpdateConfig config_;
};

}  // namespace mrio
