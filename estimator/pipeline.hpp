#pragma once
/// The Milli-RIO odometry pipeline behind one streaming API, used identically by offline runs, simulation
/// and live hardware: feed IMU samples and radar scans (slightly out of order is fine), get poses.
///
/// Per radar scan: UKF prediction over the interval (gyro for rotation, the motion model for position),
/// association of the previous scan with this one (Hungarian, gated by the policy, optionally on the
/// predicted motion), NDT (or ICP) of the associated points against the local map from the predicted
/// pose, and a gated UKF pose update.

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimator/association.hpp"
#include "estimator/doppler.hpp"
#include "estimator/motion_model.hpp"
#include "estimator/scan_matcher.hpp"
#include "estimator/types.hpp"
#include "estimator/ukf.hpp"

namespace mrio {

/// Process and initial noise of the filter, with units.
struct FilterNoiseConfig {
  double gyro_noise_density = 5e-4;           ///< [rad/s/sqrt(Hz)]
  double gyro_bias_random_walk = 4e-5;        ///< [rad/s^2/sqrt(Hz)]
  double acceleration_density = 0.6;          ///< velocity held constant: unmodelled acceleration [m/s^2/sqrt(Hz)]
  double imu_velocity_density = 0.15;         ///< velocity from the accelerometer: its bias and tilt [m/s^2/sqrt(Hz)]
  double position_density = 0.005;            ///< motion-model position error [m/sqrt(s)]
  double initial_position_sigma = 1e-3;       ///< [m]
  double initial_rotation_sigma = 0.01;       ///< [rad]
  double initial_velocity_sigma = 0.05;       ///< [m/s]
  double initial_gyro_bias_sigma = 0.005;     ///< [rad/s]
  double measurement_position_floor = 0.01;   ///< floor of the matcher's position sigma [m]
  double measurement_vertical_floor = 0.01;   ///< floor of the matcher's vertical position sigma [m]
  double measurement_rotation_floor = 0.005;  ///< floor of the matcher's rotation sigma [rad]
};

/// Everything the pipeline does, in one place.
struct PipelineConfig {
  std::string variant = "milli-rio";  ///< name, for reports
  bool use_association = true;        ///< false: match all points (the no-association ablation)
  bool use_matcher = true;            ///< false: prediction only (the IMU-only ablation)
  bool use_doppler = false;           ///< add the Doppler ego-velocity as a UKF measurement (beyond the paper)
  bool use_gravity = true;            ///< add the accelerometer's gravity direction as a UKF measurement
  double gravity_sigma_mps2 = 0.3;    ///< unmodelled acceleration in that measurement [m/s^2]
  double gravity_gate_chi2 = 16.27;   ///< chi^2, 3 dof, 99.9%
  /// Velocity from the accelerometer (v += (R f + g) dt) instead of held constant between scans, whatever
  /// model predicts the position: a tilt error then shows as a velocity error that radar corrects.
  bool imu_velocity = true;
  DopplerConfig doppler;
  bool map_all_points = true;           ///< map every valid point (true) or only the associated ones
  double doppler_gate_chi2 = 13.82;     ///< chi^2, 2 dof, 99.9%
  double doppler_vertical_scale = 8.0;  ///< > 0: also use the vertical component, its variance times this (0: drop it)
  double doppler_covariance_scale = 4.0;  ///< inflation of the least-squares covariance (angle errors)
  std::string motion_model = "lstm";  ///< the learned model (the paper's), or "constant-velocity", "imu-integration"
  std::string motion_model_file;      ///< the learned model ("lstm"); empty: the shipped models/motion_lstm.mrio
  AssociationConfig association;
  MatcherConfig matcher;
  UkfConfig ukf;
  FilterNoiseConfig noise;
  RigExtrinsics rig;
  double gravity_mps2 = 9.81;          ///< [m/s^2]
  TimeNs reorder_window = 30'000'000;  ///< IMU and radar may arrive this much out of order [ns]
  TimeNs max_imu_gap = 100'000'000;    ///< longer gaps are reported (prediction holds the last rate) [ns]
  int static_init_samples = 50;        ///< IMU samples averaged for the initial roll and pitch
};

/// One output pose.
struct PoseEstimate {
  TimeNs t = 0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();  ///< of [position, body rotation]
  bool matched = false;                        ///< the matcher converged and the update passed its gate
  double mahalanobis2 = 0.0;
  int points = 0;                         ///< valid points of the scan
  std::vector<AssociationMatch> matches;  ///< previous/current index pairs (into the scans as fed)
  double seconds = 0.0;                   ///< processing time of this scan [s]
};

/// What the pipeline survived, counted.
struct PipelineStats {
  int scans = 0, empty_scans = 0, non_finite_points = 0, out_of_order_scans = 0, out_of_order_imu = 0,
      non_finite_imu = 0, imu_gaps = 0, matcher_failures = 0, gated_updates = 0, keyframes = 0, doppler_updates = 0;
};

class OdometryPipeline {
 public:
  explicit OdometryPipeline(const PipelineConfig& config);
  ~OdometryPipeline();

  /// IMU sample in the IMU frame. Non-finite or too-old samples are counted and dropped.
  void feed_imu(const ImuSample& sample);
  /// Radar scan in the radar frame; returns the poses of the scans that became processable (those whose
  /// IMU coverage has arrived), in time order.
  std::vector<PoseEstimate> feed_radar(const RadarScan& scan);
  /// Processes whatever is still buffered (end of a recording).
  std::vector<PoseEstimate> flush();

  const PipelineStats& stats() const { return stats_; }
  const PipelineConfig& config() const { return config_; }
  const Ukf& filter() const { return ukf_; }
  std::vector<Eigen::Vector3d> map_points() const;

 private:
  std::vector<PoseEstimate> drain(bool force);
  PoseEstimate process(RadarScan scan);
  void initialise(TimeNs t);

  PipelineConfig config_;
  Ukf ukf_;
  std::unique_ptr<MotionModel> model_;
  bool model_integrates_imu_ = false;  // the model itself takes v from the accelerometer (imu-integration)
  std::unique_ptr<ScanMatcher> matcher_;
  std::vector<BodyImu> imu_;       // body-frame samples, sorted
  std::deque<RadarScan> pending_;  // scans waiting for IMU coverage, sorted
  std::optional<RadarScan> previous_;
  TimeNs last_time_ = 0;
  bool initialised_ = false;
  PipelineStats stats_;
};

/// Parses a variant name into its pipeline configuration ("milli-rio", "milli-rio-doppler", "icp", "cv",
/// "imu-only", "no-association"); throws Error naming the variants for anything else.
PipelineConfig variant_config(const std::string& name, const PipelineConfig& base = {});
/// The variants `mrio run` knows.
std::vector<std::string> known_variants();
/// The shipped learned motion model (models/motion_lstm.mrio in the source tree).
std::string default_motion_model_file();

}  // namespace mrio
