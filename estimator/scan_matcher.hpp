#pragma once
/// Scan-to-map matching behind one interface: PCL's NDT (Milli-RIO) or ICP (the ablation). The map is a
/// bounded window of the latest keyframes plus the archived ones laid near the current position (a place
/// seen before), voxel-downsampled, so the cost per frame does not grow with the run.
/// PCL stays in scan_matcher.cpp.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "estimator/ukf.hpp"

namespace mrio {

enum class MatcherType { kNdt, kIcp };

/// How the covariance of a registration is estimated.
enum class MatcherCovariance {
  kDistribution,  ///< residuals against the local map distribution plus each point's sensor noise (default)
  kPointToPoint,  ///< isotropic point-to-point residuals (Censi-style; overconfident along walls)
};

/// Measurement noise of one radar detection in spherical terms, for the registration covariance.
struct RadarPointNoise {
  double range_sigma_m = 0.05;       ///< [m]
  double azimuth_sigma_deg = 2.0;    ///< [deg]
  double elevation_sigma_deg = 6.0;  ///< coarse on single-chip arrays [deg]
};

/// Covariance of a detection at p_radar (radar frame) under the noise model, in the radar frame.
Eigen::Matrix3d radar_point_covariance(const Eigen::Vector3d& p_radar, const RadarPointNoise& noise);

/// Matcher and map parameters.
struct MatcherConfig {
  MatcherType type = MatcherType::kNdt;
  double ndt_resolution_m = 1.0;  ///< NDT voxel size [m]
  double ndt_step_size_m = 0.1;   ///< More-Thuente line search step [m]
  /// NDT cells with fewer map points carry no Gaussian. PCL's 6 leaves most cells of a sparse radar map
  /// empty; 3 is the least a covariance needs.
  int ndt_min_points_per_cell = 3;
  double transformation_epsilon = 1e-3;
  int max_iterations = 30;
  double icp_max_correspondence_m = 0.5;  ///< ICP correspondence gate [m]
  int min_points = 5;                     ///< fewer source points: no match attempted
  double keyframe_distance_m = 0.3;       ///< new keyframe after this much travel [m]
  double keyframe_angle_deg = 10.0;       ///< or this much rotation [deg]
  double keyframe_interval_s = 0.5;       ///< or this much time (densifies the map while standing still) [s]
  int max_keyframes = 50;                 ///< local window of the map (30 was 24.2 against 18.8 cm on long runs)
  /// Keyframes that left the window stay archived, and those laid within this of the current position join
  /// the map again, so a place seen before holds the pose (and the heading) it was mapped with [m] (0: off).
  /// Chosen on the tuning set's 48 runs (docs/pipeline.md, "the revisits"): 8.1 -> 7.3 cm ATE, 0.94 -> 0.79 deg.
  double revisit_radius_m = 15.0;
  int max_revisit_keyframes = 50;         ///< at most this many archived keyframes in the map (nearest first)
  int max_archived_keyframes = 20000;     ///< the archive's bound (the oldest go first)
  double map_voxel_m = 0.1;               ///< map downsampling [m]
  double min_point_sigma_m = 0.05;        ///< floor of the per-point residual std in the covariance [m]
  MatcherCovariance covariance = MatcherCovariance::kDistribution;
  int covariance_neighbours = 8;     ///< at most this many map points (nearest first) describe the local distribution
  double covariance_radius_m = 1.0;  ///< of the map within this radius of a point (NDT's scale) [m]
  RadarPointNoise point_noise;       ///< per-detection noise the pipeline attaches to the points it matches
};

/// Outcome of one registration.
struct ScanMatchResult {
  bool converged = false;
  int iterations = 0;
  double fitness = 0.0;  ///< mean squared NN distance after alignment [m^2]
  int points = 0;        ///< source points used
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();  ///< of [position, body rotation]
};

/// Registers body-frame points to the local map and maintains that map.
class ScanMatcher {
 public:
  explicit ScanMatcher(const MatcherConfig& config);
  ~ScanMatcher();
  ScanMatcher(const ScanMatcher&) = delete;
  ScanMatcher& operator=(const ScanMatcher&) = delete;

  /// True once the map holds points.
  bool has_map() const;
  /// Aligns points_body to the map starting from guess (T_world_body). point_covariances (body frame, one
  /// per point, or empty for isotropic min_point_sigma_m) feed the covariance of the result.
  ScanMatchResult match(const std::vector<Eigen::Vector3d>& points_body, const Eigen::Isometry3d& guess,
                        const std::vector<Eigen::Matrix3d>& point_covariances = {});
  /// Adds the points as a keyframe if the pose moved or turned far enough from the last keyframe, enough
  /// time passed, or the map is empty; returns whether it did.
  bool maybe_add_keyframe(const std::vector<Eigen::Vector3d>& points_body, const Eigen::Isometry3d& T_world_body,
                          double t_s);
  /// Points in the current map (after downsampling).
  std::size_t map_size() const;
  /// The map points, world frame (for pictures).
  std::vector<Eigen::Vector3d> map_points() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mrio
