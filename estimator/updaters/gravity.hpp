#pragma once
/// Gravity: the interval's mean specific force, modelled as gravity seen in the body at the interval's middle,
/// plus the centripetal term omega x v, plus the accelerometer bias. Roll and pitch stay tied to gravity (radar alone
/// observes them weakly, and every degree of tilt lifts points 9 cm at 5 m). The platform's own acceleration, which the
/// interval's mean specific force holds too and which read as tilt would pitch the filter at every start and stop, is
/// the filter's body-frame velocity change over the last window (ScanContext::velocity_rate_body): with
/// pipeline.gravity_acceleration_window_s set it widens the noise by its size, or is subtracted and widens it by what
/// the window's lag may leave of it.

#include "estimator/updaters/updater.hpp"

namespace mrio {

struct GravityUpdateConfig {
  bool enabled = true;
  double sigma_mps2 = 0.3;   ///< unmodelled acceleration in the measurement [m/s^2]
  double gate_chi2 = 16.27;  ///< chi^2, 3 dof, 99.9%
  /// The platform's acceleration is taken from the filter's velocities this long apart (0: not at all, the
  /// acceleration stays unmodelled) [s]. 0.5 s (widening, share 1) since session 12: on the 36 tuning runs
  /// milli-rio 7.99 -> 7.89 cm and 0.84 -> 0.76 deg, on the real bag's four runs 19.0 -> 17.5 cm, and the
  /// update consistent there (NIS mean 9.7 -> 3.5 for 3 dof); docs/filter.md.
  double acceleration_window_s = 0.5;
  /// Subtract that acceleration from the measurement (false: only widen the noise by it). Subtracting was the
  /// better on the t1-t6 runs (9.0 -> 7.0 cm, widening 7.9) but, with the registration's fallback, the worse on
  /// the real bag (24 cm against 19 over four runs): a hand's sway is faster than the window.
  bool compensate_acceleration = false;
  /// Subtract it where the motion model rides on its floor (a ground platform, whose velocity changes slower than
  /// the window), whatever `compensate_acceleration` says. On since session 25: on the 68 tuning runs milli-rio
  /// -0.40 +- 0.25 cm and -0.093 +- 0.047 deg, milli-rio-doppler +0.02 +- 0.27 cm; the real bag, which falls
  /// back to strapdown after 2 s, 16.0 / 15.5 -> 15.7 / 15.9 cm over four runs (docs/filter.md).
  bool compensate_riding = true;
  /// The noise widens by this share of the acceleration's size (sigma^2 += (share |a|)^2): the window's lag.
  double acceleration_share = 1.0;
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
