#pragma once
/// Does the learned motion model fit this platform? The model predicts the body's lateral and vertical
/// velocity from the IMU alone (the axes where it ignores the filter's velocity); the scan's Doppler gives
/// the same velocity independently. A platform that moves like the training runs keeps the two within their
/// noise; one that does not (a handheld sensor, swaying, walking sideways) drives their disagreement far
/// outside it. The check keeps the normalised disagreement over a sliding window and, when its mean leaves
/// the window's chi-square bound, tells the pipeline to stop trusting the model (issue 15, item 5): it
/// falls back to strapdown propagation with the Doppler velocity as the velocity measurement.

#include <deque>
#include <limits>
#include <optional>
#include <string>

#include "estimator/doppler.hpp"
#include "estimator/motion_model.hpp"
#include "estimator/updaters/updater.hpp"

namespace mrio {

struct MotionCheckConfig {
  bool enabled = true;    ///< check the learned model against the Doppler (only models that predict velocity)
  int window_scans = 20;  ///< the last scans compared
  /// A scan disagrees when its NIS exceeds this quantile of its chi-square distribution.
  double scan_quantile = 0.9;
  /// A mismatch: at least this share of the window disagrees. With an honest model each scan disagrees with
  /// probability 1 - scan_quantile, so 15 of 20 at 0.9 happens by chance with probability 1e-11 per window (the
  /// shipped scenarios, whose model errors are correlated, reach 12 of 20; 8 of 10 trips on t6_office_mixed).
  /// The test is on counts, so one wild Doppler fit (a multipath scan) cannot trigger it.
  double mismatch_fraction = 0.75;
  /// The model's velocity error the check allows for [m/s]: more than the learned-velocity updater's 0.03 m/s,
  /// because the model's error is correlated over a turn (with 0.03 m/s the shipped scenarios' windows reach
  /// 5x their chi-square bound while the model fits; a handheld platform reaches 90x).
  double tolerance_mps = 0.15;
  /// A Doppler fit from fewer inliers is not compared: on the simulated long runs the disagreeing scans are
  /// mostly fits of 6-9 points locked onto ghosts (1-1.6 m/s off the truth where the model was right).
  int min_inliers = 15;
  /// The model's inputs against its training data: the platform does not move like the training runs when
  /// the roll and pitch rates (the gyro's body x and y, their mean over sway_window_s removed) have an RMS over
  /// that window above this many times the training data's sigma of those rates (0: no such check). A hand's
  /// sway and gait do that while the lateral and vertical velocity still agree with the Doppler's: ground runs
  /// reach 1.8x, hand-held ones 3.5-7x (docs/filter.md).
  double max_sway_ratio = 3.0;
  double sway_window_s = 2.0;  ///< [s]
};

/// One scan's comparison, and whether the window now calls a mismatch.
struct MotionCheckResult {
  /// Named "motion_check": attempted when both velocities exist; accepted while they agree (NIS under
  /// scan_quantile), refused as "disagrees" otherwise. Its nis stays NaN (see nis below).
  UpdaterResult result;
  double nis = std::numeric_limits<double>::quiet_NaN();  ///< the disagreement, normalised by both noises
  bool mismatch = false;  ///< the window's mean left its bound on this scan (reported once: the check stays off after it)
  std::string reason;     ///< in words, when mismatch
};

class MotionCheck {
 public:
  /// `trained_tilt_rate_sigma`: the model's training data's sigma of the body x and y rates [rad/s] (zero:
  /// the input check is off).
  explicit MotionCheck(const MotionCheckConfig& config,
                       const Eigen::Vector2d& trained_tilt_rate_sigma = Eigen::Vector2d::Zero())
      : config_(config), trained_sigma_(trained_tilt_rate_sigma) {}
  static constexpr std::string_view kName = "motion_check";

  /// `observation`: the model's velocity for this step (none: nothing to compare); `ego`: the scan's Doppler
  /// ego-velocity (radar frame); `T_body_radar` and `omega_body` (bias-corrected rate [rad/s]) carry it into the
  /// body: v_body = R_br v_radar - omega x t_br. A scan at standstill is not compared (both are zero there).
  MotionCheckResult check(const std::optional<BodyVelocityObservation>& observation, const EgoVelocityResult& ego,
                          const Eigen::Isometry3d& T_body_radar, const Eigen::Vector3d& omega_body, bool standstill);

  /// Takes the IMU samples after the last ones seen, up to t1 (body frame), and says why the model does not
  /// fit when their roll and pitch rates leave its training data (reported once, as a mismatch is).
  std::optional<std::string> check_inputs(const std::vector<ImuSample>& imu, TimeNs t1);
  /// The roll and pitch rates' RMS over the last sway_window_s in units of the training sigma (NaN until the
  /// window is full).
  double sway_ratio() const { return sway_ratio_; }

  /// How many of the window's scans disagree, and how many it holds.
  int disagreeing() const;
  int compared() const { return static_cast<int>(window_.size()); }

 private:
  MotionCheckConfig config_;
  std::deque<bool> window_;  // whether each of the last scans compared disagreed
  bool latched_ = false;
  Eigen::Vector2d trained_sigma_;
  std::deque<std::pair<TimeNs, Eigen::Vector2d>> rates_;  // the body x, y rates over the last sway window
  TimeNs last_imu_ = std::numeric_limits<TimeNs>::min();
  double sway_ratio_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace mrio
