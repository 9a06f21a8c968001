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
  /// Add the bin's quantisation variance over the number of distinct bins the fit's inliers read,
  /// bin^2 / 12 / n_bins, to every axis of its covariance: in a steady motion a forward cone of points reads one
  /// or two whole bins, so their rounding is one error they share, which no number of points averages away
  /// (a steady 0.70 m/s reads 0.60 through 0.285 m/s bins). Points spread over many bins round apart.
  bool shared_quantisation = true;
  double gate_chi2 = 13.82;  ///< chi^2, 2 dof, 99.9% (3 dof with the vertical: + 2.45)
  /// A velocity the Doppler can no longer correct: after this many gate refusals in a row (0: never) the filter
  /// forgets its velocity (Ukf::forget, sigma `reset_sigma_mps`) and takes the next strong fit ungated. A
  /// filter whose velocity wandered while its covariance stayed small (a motion model that set the position
  /// without it) otherwise refuses every Doppler for the rest of the run and integrates the IMU open loop.
  int reset_after_gated = 10;
  double reset_sigma_mps = 2.0;  ///< [m/s] the forgotten velocity's sigma (more than a walk or a cart's speed)
  /// A reset takes only a fit of at least this many inliers (a fit of a few points can lock onto ghosts).
  int reset_min_inliers = 15;
  /// With this update in the sequence, the learned model reads the body velocity within this many sigma of its
  /// training runs' (PipelineConfig::motion_model_velocity_clamp_sigma otherwise). The Doppler measures the
  /// forward velocity, which the network, trained at up to 0.8 m/s (2 sigma), underestimates beyond: its step
  /// was 8% short at 1.2 m/s. Chosen on the tuning set (docs/filter.md).
  double model_velocity_clamp_sigma = 1.0;
};

class DopplerVelocityUpdater : public Updater {
 public:
  explicit DopplerVelocityUpdater(const DopplerUpdateConfig& config) : config_(config) {}
  std::string_view name() const override { return "doppler"; }
  UpdaterResult update(Ukf& ukf, const ScanContext& ctx) override;
  /// Resets the velocity at the next strong fit, whatever the gate says: the pipeline asks for it when it
  /// retires the learned model, whose velocity the state holds.
  void request_reset() { reset_requested_ = true; }
  /// Gate refusals since the last accepted update.
  int gated_in_a_row() const { return gated_in_a_row_; }

 private:
  DopplerUpdateConfig config_;
  int gated_in_a_row_ = 0;
  bool reset_requested_ = false;
};

}  // namespace mrio
