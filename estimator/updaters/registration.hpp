#pragma once
/// Registration: the scan's points (the associated ones, or all of them) matched against the local map by
/// NDT or ICP from the predicted pose, taken as a pose measurement. The updater owns the association of
/// consecutive scans (Hungarian, gated by the policy on the predicted motion), the matcher and the map's
/// upkeep. With the extrinsic block on, the matcher measures T_world_radar through the extrinsic the points
/// were moved with, so the measurement is h(x) = T_world_body T_body_radar T_body_radar_used^-1.

#include <memory>
#include <optional>
#include <vector>

#include "estimator/association.hpp"
#include "estimator/scan_matcher.hpp"
#include "estimator/updaters/updater.hpp"

namespace mrio {

struct RegistrationConfig {
  bool enabled = true;          ///< false: no radar registration (the IMU-only ablation)
  bool use_association = true;  ///< false: match all points (the no-association ablation)
  bool map_all_points = true;   ///< map every valid point (true) or only the associated ones
  double position_floor_m = 0.01;    ///< floor of the matcher's position sigma [m]
  /// Floor of its world-vertical position sigma [m]: a point's height is its range times its elevation, whose
  /// error (6 deg and the array's phase-mismatch bias) is decimetres at a few metres; the matcher's own
  /// covariance claimed centimetres, and the map's climb makes it a drift. 0.5 m: chosen on the 48 tuning runs
  /// with the floor and the revisits (docs/filter.md), checked on the real bag (0.1 m before).
  double vertical_floor_m = 0.5;
  double rotation_floor_rad = 0.005;  ///< floor of its rotation sigma [rad]
  double gate_chi2 = 22.46;           ///< chi^2, 6 dof, 99.9%
  /// The associated set must hold this many points, or the scan is matched another way (the fallback, counted
  /// in the health report by fallback_reason); 0: never, the default. Measured (docs/filter.md): on the
  /// simulated tuning runs 8 lowers the ATE (8.6 -> 7.7 cm over eighteen runs) but doubles the rotation error on
  /// the lab loops and the figure-eight (0.45 -> 1.2 deg), and on the real bag larger thresholds were worse: it
  /// is there to be switched on, not on.
  int fallback_min_points = 0;
  /// And its horizontal spread (the smaller principal standard deviation of the points' world-horizontal
  /// positions) must reach this, or the scan is matched another way: points along one wall leave the pose along
  /// that wall to the prior [m]; 0: never (the default: on the shipped runs its gain was inside their noise).
  double fallback_min_spread_m = 0.0;
  /// Before all points: the association once more with its distance gates (MaxValue, MaxLateral, the forward
  /// margin) this many times wider, kept if that set passes both tests ("wider gate"); 1 or less: straight to all
  /// points (the default: 3 was as good on the shipped runs, worse on the bag).
  double fallback_gate_scale = 1.0;
  /// With the time-offset or extrinsic block on: whether the registration corrects them (true) or only considers
  /// them (false, the default: a Schmidt update that corrects the pose and leaves the two blocks to the Doppler,
  /// gravity and floor updates). The map is built from the filter's own poses and extrinsic, so against it the
  /// registration mostly reads back the values the map was built with; correcting with that, the extrinsic's yaw
  /// ran 1-2.4 deg off on the calibration dance where the Schmidt update keeps it within 0.4 deg (docs/filter.md).
  bool corrects_calibration = false;
};

/// Whether a set of points is strong enough to register alone.
enum class WeakPointSet { kNo, kTooFew, kBadlySpread };
/// The test of RegistrationConfig's fallback_min_points and fallback_min_spread_m on points in the body frame;
/// R_world_body levels them for the spread.
WeakPointSet weak_point_set(const std::vector<Eigen::Vector3d>& points_body, const Eigen::Matrix3d& R_world_body,
                            const RegistrationConfig& config);
/// The health report's words for a fallback: why, and what the scan was matched with instead ("too few associated
/// points: wider gate", "associated points badly spread: all points", ...); empty for kNo.
std::string_view fallback_reason(WeakPointSet why, bool wider_gate);

class RegistrationUpdater : public Updater {
 public:
  RegistrationUpdater(const RegistrationConfig& config, const AssociationConfig& association,
                      const MatcherConfig& matcher);
  ~RegistrationUpdater() override;
  std::string_view name() const override { return "registration"; }
  UpdaterResult update(Ukf& ukf, const ScanContext& ctx) override;
  /// After every scan's updates (the first scan's too): the map's keyframe upkeep at the final pose, and the
  /// scan kept for the next association. `updated`: update() ran on this scan.
  void finish_scan(const RadarScan& scan, const Eigen::Isometry3d& T_world_body, const Eigen::Isometry3d& T_body_radar,
                   bool updated);
  /// The previous/current index pairs of the last update.
  const std::vector<AssociationMatch>& matches() const { return matches_; }
  const ScanMatcher& matcher() const { return *matcher_; }
  int keyframes() const { return keyframes_; }

 private:
  RegistrationConfig config_;
  AssociationConfig association_;
  MatcherConfig matcher_config_;
  std::unique_ptr<ScanMatcher> matcher_;
  std::optional<RadarScan> previous_;
  std::vector<AssociationMatch> matches_;
  /// The matcher's measurement from used_body_ on the filter (the update after the points are chosen).
  UpdaterResult match(Ukf& ukf, const ScanContext& ctx);
  std::vector<Eigen::Vector3d> used_body_;  // the points the last update matched, body frame
  std::vector<Eigen::Matrix3d> used_cov_;   // and their covariances
  int keyframes_ = 0;
};

}  // namespace mrio
