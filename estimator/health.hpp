#pragma once
/// The filter's health over a run (PX4 ekf2's innovation test ratios and fault flags, in our terms): per
/// updater the counts (attempted, accepted, refused by reason) and the NIS statistics against their
/// chi-square intervals, a run-level flag when an updater's NIS mean leaves its 99% interval, and a
/// divergence flag (covariance blow-up, a non-finite state, or a run of refused innovations).

#include <map>
#include <string>
#include <vector>

#include "estimator/time.hpp"
#include "estimator/ukf.hpp"
#include "estimator/updaters/updater.hpp"

namespace mrio {

/// Quantile of the chi-square distribution with `dof` degrees of freedom (p in (0, 1)).
double chi2_quantile(double p, double dof);
/// Its cumulative distribution function.
double chi2_cdf(double x, double dof);

/// When a run counts as diverged.
struct HealthConfig {
  double max_position_sigma_m = 10.0;  ///< the filter's position sigma (largest axis) above this [m]
  int max_refused_in_a_row = 20;       ///< or this many gated updates in a row of one updater (innovation blow-up)
};

/// One updater over a run.
struct UpdaterHealth {
  std::string name;
  int attempted = 0, accepted = 0;
  std::map<std::string, int> refused;  ///< by reason
  std::map<std::string, int> fallbacks;  ///< attempts formed the weaker way (UpdaterResult::fallback), by reason
  int nis_count = 0;                   ///< innovations formed (accepted or gated)
  double nis_sum = 0.0, dof_sum = 0.0;
  int nis_inside_95 = 0;  ///< innovations whose NIS lies inside its two-sided 95% chi-square interval
  int refused_in_a_row = 0, max_refused_in_a_row = 0;

  double nis_mean() const { return nis_count ? nis_sum / nis_count : 0.0; }
  double dof_mean() const { return nis_count ? dof_sum / nis_count : 0.0; }
  double fraction_inside_95() const { return nis_count ? static_cast<double>(nis_inside_95) / nis_count : 0.0; }
  /// The 99% interval of the NIS mean if the filter were consistent (the sum is chi^2 with dof_sum dof).
  double nis_mean_low_99() const;
  double nis_mean_high_99() const;
  /// The NIS mean lies outside that interval.
  bool nis_inconsistent() const;
};

/// A whole run's health.
struct HealthReport {
  std::vector<UpdaterHealth> updaters;
  bool nis_flag = false;       ///< some updater's NIS mean left its 99% interval
  bool diverged = false;       ///< see HealthConfig
  TimeNs diverged_at = 0;      ///< first scan at which it did [ns]
  std::string divergence;      ///< what diverged, in words
  bool motion_fallback = false;   ///< the learned motion model was found not to fit and was replaced
  TimeNs motion_fallback_at = 0;  ///< the scan at which it was [ns]
  std::string motion_fallback_reason;
  std::vector<std::string> warnings;  ///< one line per flag, for people
};

/// Collects the updaters' results scan by scan.
class HealthMonitor {
 public:
  explicit HealthMonitor(const HealthConfig& config = {}) : config_(config) {}
  void add(const UpdaterResult& r);
  /// After a scan's updates: the covariance and state checks.
  void check(const Ukf& ukf, TimeNs t);
  /// The pipeline stopped trusting its motion model at t, for `why` (reported, not a failure).
  void fall_back(TimeNs t, const std::string& why);
  HealthReport report() const;

 private:
  UpdaterHealth& entry(std::string_view name);
  void diverge(TimeNs t, const std::string& what);
  HealthConfig config_;
  std::vector<UpdaterHealth> updaters_;
  bool diverged_ = false;
  TimeNs diverged_at_ = 0;
  std::string divergence_;
  bool fallback_ = false;
  TimeNs fallback_at_ = 0;
  std::string fallback_why_;
  std::string pending_blow_up_;  // set by add(), reported with the scan's time by check()
};

}  // namespace mrio
