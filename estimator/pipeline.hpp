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
  double initial_rotation_sigma = 0.01;       ///< roll and pitch [rad]
  double initial_yaw_sigma = 1e-4;            ///< the first pose defines the heading [rad]
  double initial_velocity_sigma = 0.05;       ///< [m/s]
  double initial_gyro_bias_sigma = 0.005;     ///< [rad/s]
  double measurement_position_floor = 0.01;   ///< floor of the matcher's position sigma [m]
  double measurement_vertical_floor = 0.01;   ///< floor of the matcher's vertical position sigma [m]
  double measurement_rotation_floor = 0.005;  ///< floor of the matcher's rotation sigma [rad]
};

/// Standstill: when (nearly) every point of a scan has zero Doppler and the IMU agrees (no horizontal
/// acceleration, no yaw rate), the position holds through the prediction, and the filter takes a
/// zero-velocity update (body velocity 0) and a zero-yaw-rate update (the gyro's mean rate about
/// world-vertical is its bias). They hold the pose while registration against a young map would wander,
/// and the last observes the yaw-rate bias, which nothing else does.
struct StandstillConfig {
  bool enabled = true;
  double max_doppler_mps = 0.05;  ///< |Doppler| of a point at standstill (TI reports whole bins: 0 exactly) [m/s]
  double min_fraction = 0.9;      ///< of the points with SNR >= min_snr_db (CFAR false alarms are the rest)
  int min_points = 8;             ///< fewer points: no decision
  double min_snr_db = 10.0;       ///< [dB]
  /// the accelerometer's mean horizontal acceleration (gravity removed) stays under this [m/s^2]
  double max_horizontal_accel_mps2 = 0.2;
  double max_yaw_rate_radps = 0.02;     ///< and its yaw rate (bias removed) this [rad/s]
  double velocity_sigma_mps = 0.03;     ///< standing still to within this (vibration; speeds under a bin) [m/s]
  double yaw_rate_sigma_radps = 0.002;  ///< true yaw rate at standstill, on top of the gyro's white noise [rad/s]
  double gate_chi2 = 11.34;             ///< chi^2, 3 dof, 99%: a scan whose Doppler hides slow motion is refused
};

/// True when at least min_points points of the scan pass min_snr_db and min_fraction of them show no Doppler.
bool shows_standstill(const RadarScan& scan, const StandstillConfig& config);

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
  /// Take the learned model's velocity on the axes it predicts from the IMU alone (lateral and vertical for
  /// the shipped model) as a measurement. Without it nothing observes those components, the filter's
  /// velocity wanders by the accelerometer's bias (1 m/s vertical after 25 s), and through the gravity
  /// update's centripetal term it tilts the attitude.
  bool learned_velocity = true;
  double learned_velocity_sigma_mps = 0.03;  ///< [m/s]
  DopplerConfig doppler;
  StandstillConfig standstill;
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
  bool standstill = false;                     ///< the scan showed standstill and the update passed its gate
  double mahalanobis2 = 0.0;
  int points = 0;                         ///< valid points of the scan
  std::vector<AssociationMatch> matches;  ///< previous/current index pairs (into the scans as fed)
  double seconds = 0.0;                   ///< processing time of this scan [s]
};

/// What the pipeline survived, counted.
struct PipelineStats {
  int scans = 0, empty_scans = 0, non_finite_points = 0, out_of_order_scans = 0, out_of_order_imu = 0,
      non_finite_imu = 0, imu_gaps = 0, matcher_failures = 0, gated_updates = 0, keyframes = 0, doppler_updates = 0,
      standstill_updates = 0, learned_velocity_updates = 0;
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
  bool standstill_update(const Eigen::Vector3d& mean_gyro, double duration_s);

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
