#pragma once
/// Trajectory evaluation with the conventions of the field's standard tool (evo): timestamp association,
/// alignment (none / origin / SE(3) Umeyama / Sim(3), and the visual-inertial convention origin-yaw), absolute
/// pose error statistics, and relative error over sub-trajectories of fixed path length.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "estimator/trajectory.hpp"

namespace mrio {

/// How the estimate is aligned to the reference before errors are taken.
enum class Alignment {
  kNone,    ///< as is
  kOrigin,  ///< first matched estimate pose moved onto the first matched reference pose
  /// First matched positions made equal and the estimate turned about the vertical only, by the yaw that best maps
  /// its first rotation onto the reference's (rpg_trajectory_evaluation's "posyaw" on one pose, the convention of
  /// Zhang & Scaramuzza 2018 for visual-inertial odometry): an estimator whose z axis is gravity keeps its own
  /// roll and pitch, so an error in its first attitude is not turned into height error along the whole path.
  kOriginYaw,
  kSE3,   ///< Umeyama least squares on the matched positions, no scale
  kSim3,  ///< Umeyama with scale
};

std::string_view to_string(Alignment a);
/// Parses "none", "origin", "origin-yaw", "se3", "sim3"; nullopt otherwise.
std::optional<Alignment> parse_alignment(std::string_view name);

/// Evaluation settings.
struct EvalConfig {
  TimeNs max_dt = 10'000'000;                            ///< max timestamp difference to associate [ns]
  Alignment alignment = Alignment::kSE3;                 ///< alignment of the estimate onto the reference
  std::vector<double> rpe_segments_m = {1.0, 2.0, 5.0};  ///< sub-trajectory lengths for relative error [m]
};

/// Summary statistics of one error series, as evo reports them (std is the population std).
struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0;
};

/// Computes the statistics of a series; all zero for an empty series.
ErrorStats compute_stats(std::vector<double> values);

/// Result of a similarity alignment y ~ scale * R * x + t.
struct AlignmentResult {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

/// Umeyama (1991) least-squares alignment of point sets x (source) onto y (target), 3 x n each.
/// With with_scale false the scale is fixed at 1. Throws Error for fewer than 2 points (3 for a
/// rotation that is not determined) or mismatched sizes.
AlignmentResult umeyama_alignment(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y, bool with_scale);

/// The yaw theta that maximises trace(Rz(theta) C) (rpg_trajectory_evaluation's get_best_yaw). With
/// C = R_est R_ref^T, Rz(theta) is the rotation about the vertical that best maps R_est onto R_ref.
double best_yaw(const Eigen::Matrix3d& C);

/// Pairs of (reference index, estimate index), matched by nearest timestamp within max_dt the way evo
/// does it: the shorter trajectory's poses each take the nearest pose of the longer one.
std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& reference, const Trajectory& estimate,
                                                           TimeNs max_dt);

/// Relative error over sub-trajectories of one length.
struct RpeResult {
  double segment_m = 0.0;    ///< nominal sub-trajectory length [m]
  ErrorStats trans_pct;      ///< translational error as % of segment length
  ErrorStats rot_deg_per_m;  ///< rotational error per metre [deg/m]
};

/// Everything `mrio eval` reports.
struct EvalResult {
  std::size_t reference_poses = 0;
  std::size_t estimate_poses = 0;
  std::size_t matched = 0;
  Alignment alignment = Alignment::kSE3;
  TimeNs max_dt = 0;
  AlignmentResult T_ref_est;           ///< alignment applied to the estimate
  ErrorStats ate_trans_m;              ///< |p_est - p_ref| [m]
  ErrorStats ate_rot_deg;              ///< angle(R_ref^-1 R_est) [deg]
  ErrorStats ate_vertical_m;           ///< |z_est - z_ref|, the height part of ate_trans_m [m]
  std::vector<RpeResult> rpe;          ///< one per configured segment length
  double reference_length_m = 0.0;     ///< path length of the matched reference poses [m]
  std::vector<TimeNs> times;           ///< times of the matched reference poses
  std::vector<double> trans_errors_m;  ///< per matched pose
  std::vector<double> rot_errors_deg;  ///< per matched pose
};

/// Associates, aligns and scores `estimate` against `reference`. Throws Error when no pose matches or
/// the alignment is underdetermined.
EvalResult evaluate(const Trajectory& reference, const Trajectory& estimate, const EvalConfig& config = {});

/// The matched, aligned pairs that evaluate() scores: reference poses and the estimate moved by the alignment.
struct AlignedPairs {
  std::vector<Eigen::Isometry3d> T_world_ref;
  std::vector<Eigen::Isometry3d> T_world_est;
  std::vector<TimeNs> times;           ///< the reference poses' times
  std::vector<TimeNs> estimate_times;  ///< the estimate poses' times (within max_dt of times)
  AlignmentResult alignment;
};
AlignedPairs align_pairs(const Trajectory& reference, const Trajectory& estimate, const EvalConfig& config);
/// evaluate() on pairs already aligned by align_pairs() (for callers that need the pairs too).
EvalResult evaluate_pairs(const AlignedPairs& pairs, std::size_t reference_poses, std::size_t estimate_poses,
                          const EvalConfig& config);

/// Relative error over sub-trajectories of length segment_m along the reference path: for every start i the
/// first j whose path distance from i reaches segment_m; error E = (Tr_i^-1 Tr_j)^-1 (Te_i^-1 Te_j).
RpeResult relative_error(const std::vector<Eigen::Isometry3d>& T_world_ref,
                         const std::vector<Eigen::Isometry3d>& T_world_est, double segment_m);

}  // namespace mrio
