#pragma once
/// Doppler ego-velocity: the scan's radial velocities give the radar's own velocity (RANSAC least squares,
/// estimator/doppler.hpp), measured against the state's R_br^T (R_wb^T v + omega x t_br), with the
/// extrinsic and the time offset taken from the state (so that both are estimated where their blocks are on).

#include "estimator/doppler.hpp"
#include "estimator/updaters/updater.hpp"

namespace mrio {

struct DopplerUpdateConfig {
  bool enabled = false;           ///< the milli-rio-doppler variant (beyond the paper)
  DopplerConfig ego;              ///< the ego-velocity estimate
  double covariance_scale = 4.0;  ///< inflation of the least-squares covariance (angle errors)
  /// > 0: also use the vertical component, its variance times this (0: drop it). Elevation is coarse on
  /// this array, so its error far exceeds the least-squares covariance.
  double vertical_scale = 8.0;
  double gate_chi2 = 13.82;  ///< chi^2, 2 dof, 99.9% (3 dof with the vertical: + 2.45)
};

class DopplerVelocityUpdater : public Updater {
 public:
  explicit DopplerVelocityUpdater(const DopplerUpdateConfig& config) : config_(config) {}
  std::string_view name() const override { return "doppler"; }
  UpdaterResult update(Ukf& ukf, const ScanContext& ctx) override;

 private:
  DopplerUpdateConfig config_;
};

}  // namespace mrio
