#pragma once
/// The Milli-RIO odometry pipeline behind one streaming API, used identically by offline runs, simulation
/// and live hardware: feed IMU samples and radar scans (slightly out of order is fine), get poses.
///
/// Per radar scan: the propagator moves the filter to the scan's time on the IMU clock (radar stamp minus
/// the radar-IMU time offset), then each enabled updater takes its measurement (learned velocity, gravity,
/// standstill, Doppler ego-velocity, registration of the associated points against the local map), then
/// the map is kept up. Every updater's result goes to the run's health report.

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "estimator/association.hpp"
#include "estimator/health.hpp"
#include "estimator/motion_check.hpp"
#include "estimator/motion_model.hpp"
#include "estimator/propagator.hpp"
#include "estimator/scan_matcher.hpp"
#include "estimator/types.hpp"
#include "estimator/ukf.hpp"
#include "estimator/updaters/baro.hpp"
#include "estimator/updaters/doppler_velocity.hpp"
#include "estimator/updaters/floor.hpp"
#include "estimator/updaters/gravity.hpp"
#include "estimator/updaters/learned_velocity.hpp"
#include "estimator/updaters/registration.hpp"
#include "estimator/updaters/standstill.hpp"

namespace mrio {

/// Everything the pipeline does, in one place. The YAML keys, units and ranges of every field are in
/// estimator/config_schema.cpp (docs/pipeline-config.md is generated from it).
struct PipelineConfig {
  std::string variant = "milli-rio";  ///< name, for reports
  std::string motion_model = "lstm";  ///< the learned model (the paper's), or "constant-velocity", "imu-integration"
  std::string motion_model_file;      ///< the learned model ("lstm"); empty: the shipped models/motion_lstm.mrio
  /// The learned model reads the body velocity within this many sigma of its training runs' and moves at
  /// constant velocity beyond (LstmMotionModel; with the Doppler update, doppler.model_velocity_clamp_sigma)
  double motion_model_velocity_clamp_sigma = 4.0;
  /// Velocity from the accelerometer (v += (R (f - b_a) + g) dt) instead of held constant between scans,
  /// whatever model predicts the position: a tilt error then shows as a velocity error that radar corrects.
  bool imu_velocity = true;
  StateConfig state;
  FilterNoiseConfig noise;
  UkfConfig ukf;  ///< its gate_chi2 is the registration's gate
  LearnedVelocityConfig learned_velocity;
  GravityUpdateConfig gravity;
  BaroConfig baro;  ///< with it enabled, the state has the barometer's bias
  StandstillConfig standstill;
  DopplerUpdateConfig doppler;
  FloorConfig floor;               ///< with it enabled, the state has the floor's height
  MotionCheckConfig motion_check;  ///< the learned model against the Doppler, and the fallback when it does not fit
  RegistrationConfig registration;
  AssociationConfig association;
  MatcherConfig matcher;
  HealthConfig health;
  RigExtrinsics rig;
  double gravity_mps2 = 9.81;          ///< [m/s^2]
  TimeNs reorder_window = 30'000'000;  ///< IMU and radar may arrive this much out of order [ns]
  TimeNs max_imu_gap = 100'000'000;    ///< longer gaps are reported (prediction holds the last rate) [ns]
  int static_init_samples = 50;        ///< IMU samples averaged for the initial roll and pitch
};

/// One output pose.
struct PoseEstimate {
  TimeNs t = 0;       ///< the scan's time on the IMU clock (its stamp minus the time offset) [ns]
  TimeNs stamp = 0;   ///< the scan's own stamp [ns]
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();  ///< of [position, body rotation]
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();    ///< the body's velocity in the world frame [m/s]
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  ///< the filter's gyro bias, body frame [rad/s]
  bool matched = false;                        ///< registration converged and its update passed the gate
  bool standstill = false;                     ///< the scan showed standstill and the update passed its gate
  double mahalanobis2 = 0.0;                   ///< registration's NIS (0 when none was formed)
  int points = 0;                              ///< valid points of the scan
  std::vector<AssociationMatch> matches;       ///< previous/current index pairs (into the scans as fed)
  std::vector<UpdaterResult> updates;          ///< every updater's outcome on this scan, in order
  double seconds = 0.0;                        ///< processing time of this scan [s]
};

/// What the pipeline survived, counted.
struct PipelineStats {
  int scans = 0, empty_scans = 0, non_finite_points = 0, out_of_order_scans = 0, out_of_order_imu = 0,
      non_finite_imu = 0, imu_gaps = 0, matcher_failures = 0, gated_updates = 0, keyframes = 0, doppler_updates = 0,
      standstill_updates = 0, learned_velocity_updates = 0, baro_updates = 0;
  int non_finite_baro = 0, out_of_order_baro = 0;  ///< barometer samples dropped
  /// Scans processed before the IMU had reached their time (the next scan made them stale, or the end of
  /// the data came): live, an IMU stream lagging by more than a frame; their propagation ends early.
  int scans_ahead_of_imu = 0;
};

class OdometryPipeline {
 public:
  explicit OdometryPipeline(const PipelineConfig& config);
  ~OdometryPipeline();

  /// IMU sample in the IMU frame. Non-finite or too-old samples are counted and dropped.
  void feed_imu(const ImuSample& sample);
  /// Barometer sample on the IMU clock (ignored unless config.baro.enabled). A non-finite or non-positive
  /// pressure, or a time not after the previous sample's, is counted and dropped.
  void feed_baro(const BaroSample& sample);
  /// Radar scan in the radar frame; returns the poses of the scans that became processable (those whose
  /// IMU coverage has arrived), in time order.
  std::vector<PoseEstimate> feed_radar(const RadarScan& scan);
  /// The poses of the buffered scans whose IMU coverage has arrived since (what feed_radar returns, without a
  /// scan): a live caller asks after each IMU sample, so a scan's pose comes when its IMU does, not a frame later.
  std::vector<PoseEstimate> ready();
  /// Processes whatever is still buffered (end of a recording).
  std::vector<PoseEstimate> flush();
  /// The poses of scans returned before and run again since (the motion check's rewind), oldest first, each
  /// once: an offline caller replaces its earlier poses of those stamps with them; a live one may ignore them
  /// (their times are in the past).
  std::vector<PoseEstimate> take_revised();

  const PipelineStats& stats() const { return stats_; }
  const PipelineConfig& config() const { return config_; }
  const Ukf& filter() const { return ukf_; }
  HealthReport health() const { return health_.report(); }
  std::vector<Eigen::Vector3d> map_points() const;

 private:
  std::vector<PoseEstimate> drain(bool force);
  TimeNs imu_time(TimeNs stamp) const;
  ScanContext context(const RadarScan& scan) const;
  PoseEstimate process(RadarScan scan);
  void record(PoseEstimate& est, const UpdaterResult& r);
  void initialise(TimeNs t);
  std::unique_ptr<RegistrationUpdater> make_registration() const;
  /// The learned model does not fit this platform: strapdown from now on, the Doppler as the velocity measurement.
  void fall_back();
  /// What a scan found before it was processed, to go back to.
  struct Rewind {
    RadarScan scan;
    Ukf ukf;
    TimeNs last_time = 0, last_stamp = 0;
    TimeNs t = 0;                              // the scan's IMU time
    bool compared = false, disagreed = false;  // the motion check's verdict on it
    bool initialised = false;                  // the filter had been initialised before it
  };
  void remember(RadarScan scan, Rewind before);
  /// The motion check gave up on the model at `scan`: back to before the first disagreeing scan of the last
  /// window (`whole_history`: the oldest scan of it the filter was initialised before: the inputs spoil them
  /// all), fall back, and run the remembered scans and this one again.
  PoseEstimate rewind_and_fall_back(RadarScan scan, Rewind current, const std::string& why, bool whole_history = false);

  PipelineConfig config_;
  Ukf ukf_;
  Propagator propagator_;
  std::unique_ptr<StandstillUpdater> standstill_;      // its detector decides before the prediction
  std::unique_ptr<RegistrationUpdater> registration_;  // null in the IMU-only ablation
  std::vector<Updater*> updaters_;                     // the enabled ones, in order
  std::vector<std::unique_ptr<Updater>> owned_;
  std::optional<MotionCheck> motion_check_;     // set while a learned model is checked
  std::unique_ptr<DopplerVelocityUpdater> doppler_standby_;  // the Doppler update fall_back puts in the sequence
  DopplerVelocityUpdater* doppler_ = nullptr;                // the Doppler update in the sequence or on standby
  std::unique_ptr<MotionModel> retired_model_;  // the model replaced by fall_back (an updater still refers to it)
  std::deque<Rewind> history_;  // the last window's scans while the model is checked
  bool replaying_ = false;      // running remembered scans again after a rewind
  std::vector<PoseEstimate> revised_;  // their poses, until take_revised()
  /// The filter's body-frame velocity after each scan (IMU time), for the gravity update's acceleration.
  std::deque<std::pair<TimeNs, Eigen::Vector3d>> body_velocity_;
  BaroBuffer baro_;
  DopplerBinTracker doppler_bin_;  // the chip's Doppler bin, learnt from the scans where the config has none
  /// The ego-velocity fit's configuration for this scan: the Doppler bin where known, and its quantisation floor.
  DopplerConfig doppler_config() const { return with_quantisation_floor(config_.doppler.ego, doppler_bin_); }
  double baro_reference_height_ = 0.0;  // the filter's height where the barometer's reference was taken
  HealthMonitor health_;
  std::deque<RadarScan> pending_;  // scans waiting for IMU coverage, sorted
  TimeNs last_time_ = 0;           // the filter's time (IMU clock)
  TimeNs last_stamp_ = 0;          // the last processed scan's stamp
  bool initialised_ = false;
  PipelineStats stats_;
};

/// Parses a variant name into its pipeline configuration ("milli-rio", "milli-rio-doppler", "icp", "cv",
/// "imu-only", "no-association"); throws Error naming the variants for anything else.
PipelineConfig variant_config(const std::string& name, const PipelineConfig& base = {});
/// The variants `mrio run` knows.
std::vector<std::string> known_variants();
/// The shipped learned motion model's path inside the data folder (estimator/data_files.hpp).
inline constexpr const char* kShippedMotionModel = "models/motion_lstm.mrio";
/// The shipped learned motion model's file; throws Error where the data folder or the file is missing.
std::string default_motion_model_file();

}  // namespace mrio
