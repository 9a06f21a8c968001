#pragma once
/// The propagator owns the IMU: the body-frame sample buffer, the motion model, and the process noise. It
/// moves the filter from one radar time to the next (strapdown rotation from the bias-corrected gyro,
/// velocity from the bias-corrected accelerometer where configured, position from the motion model), and
/// answers what the IMU read over an interval or at an instant. One place decides what integrates what.

#include <memory>
#include <vector>

#include "estimator/motion_model.hpp"
#include "estimator/ukf.hpp"

namespace mrio {

/// The floor block's sigma before the floor is located (it is nothing to the filter until then) [m].
constexpr double kFloorUnknownSigma = 10.0;
/// Whether the filter's floor block has been set (its sigma well under kFloorUnknownSigma).
bool floor_located(const Ukf& ukf);

/// Process and initial noise of the filter's always-present blocks, with units.
struct FilterNoiseConfig {
  double gyro_noise_density = 5e-4;           ///< [rad/s/sqrt(Hz)]
  double gyro_bias_random_walk = 4e-5;        ///< [rad/s^2/sqrt(Hz)]
  double acceleration_density = 0.6;          ///< velocity held constant: unmodelled acceleration [m/s^2/sqrt(Hz)]
  double imu_velocity_density = 0.15;         ///< velocity from the accelerometer: its noise and tilt [m/s^2/sqrt(Hz)]
  double position_density = 0.005;            ///< motion-model position error [m/sqrt(s)]
  double initial_position_sigma = 1e-3;       ///< [m]
  double initial_rotation_sigma = 0.01;       ///< roll and pitch [rad]
  double initial_yaw_sigma = 1e-4;            ///< the first pose defines the heading [rad]
  double initial_velocity_sigma = 0.05;       ///< [m/s]
  double initial_gyro_bias_sigma = 0.005;     ///< [rad/s]
};

/// The optional state blocks: whether each is estimated, its initial value and sigma, and its random walk.
struct StateConfig {
  bool accel_bias = false;                      ///< estimate the accelerometer bias
  double initial_accel_bias_sigma_mps2 = 0.05;  ///< [m/s^2]
  double accel_bias_random_walk = 1e-3;         ///< [m/s^3/sqrt(Hz)]
  bool time_offset = false;                     ///< estimate the radar-IMU time offset online
  double initial_time_offset_s = 0.0;           ///< radar stamp minus IMU time, used fixed when not estimated [s]
  double initial_time_offset_sigma_s = 0.01;    ///< [s]
  double time_offset_random_walk = 1e-5;        ///< [s/sqrt(s)]
  bool extrinsic = false;                       ///< estimate T_body_radar online (from the rig as the start)
  double initial_extrinsic_rotation_sigma_rad = 0.05;  ///< [rad]
  double initial_extrinsic_translation_sigma_m = 0.03;  ///< [m]
  double extrinsic_rotation_random_walk = 1e-5;         ///< [rad/sqrt(s)]
  double extrinsic_translation_random_walk = 1e-5;      ///< [m/sqrt(s)]
  /// The barometer's bias (set by the pipeline when it takes a barometer, not a key of its own).
  bool baro_bias = false;
  double initial_baro_bias_sigma_m = 0.3;  ///< [m]
  double baro_bias_random_walk = 0.01;     ///< weather and ventilation [m/sqrt(s)]
  /// The registration's map as a frame of its own that may sit higher or lower than the world: the array's
  /// elevation bias makes a surface seen from nearer look lower, so scan-to-map matching climbs or sinks at
  /// a rate per metre travelled that no other measurement shares. With the block, the registration measures
  /// the map frame's pose and the world height stays with the velocity, gravity and barometer. Only where the
  /// variant registers (the pipeline leaves the block out otherwise).
  bool map_height = true;
  double initial_map_height_sigma_m = 1e-3;  ///< [m] (the map starts at the first pose)
  double map_height_random_walk = 0.01;      ///< per metre travelled horizontally [m/sqrt(m)]
  /// With the map height: its steady climb per metre moved along the radar's horizontal boresight (the
  /// elevation bias as a rate), estimated; the random walk above is then what is left around it.
  bool map_climb = false;
  double initial_map_climb_sigma = 0.02;  ///< [m/m]
  double map_climb_random_walk = 1e-4;    ///< per metre travelled horizontally [(m/m)/sqrt(m)]
  /// The floor's world height (set by the pipeline when the floor update is on, not a key of its own). It
  /// starts unknown; the floor updater sets it from the first scans that see the floor.
  bool floor_height = false;
  /// How far the floor's height may wander per metre travelled horizontally (ramps, thresholds, the floor
  /// update's own scene-dependent bias) [m/sqrt(m)]
  double floor_height_random_walk = 0.005;
  /// With the floor and a motion model that rides on the floor (the learned one): the floor's height follows
  /// the slope the body's attitude says it stands on, moving by that slope . the horizontal step. The body's
  /// up axis at the start, where the platform stands on a level floor, is the floor's normal in the body frame.
  /// A slope under `floor_slope_from` is read as the attitude's error and the floor held level; above it the
  /// share of the slope followed rises smoothly to all of it at `floor_slope_from` + `floor_slope_blend`.
  bool floor_follows_slope = true;
  double floor_slope_from = 0.04;   ///< [m/m] (2.3 deg)
  double floor_slope_blend = 0.02;  ///< [m/m]
  /// With the floor located and a motion model that rides on it: the body's height moves with the floor's (the
  /// slope followed, the floor's walk) instead of by the velocity's vertical. A ground platform's height is its
  /// floor's plus its wheels': the velocity's vertical (the pitch's error times the speed) does not move it, and
  /// the floor update's band of returns, whose mean moves with what stands on the floor, holds the height above
  /// the floor that the floor's location found instead of moving the body.
  bool ride_on_floor = true;

  StateLayout layout() const {
    return StateLayout(accel_bias, time_offset, extrinsic, baro_bias, map_height, map_height && map_climb,
                       floor_height);
  }
};

/// Mean body-frame specific force and rate of the samples stamped in an interval.
struct ImuMean {
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< [m/s^2]
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< [rad/s]
  int n = 0;                                        ///< samples averaged
  double duration_s = 0.0;                          ///< length of the interval [s]
};

/// The slope of the floor under a body that rides on it, as the floor's height follows it: the gradient
/// (dz/dx, dz/dy in the world) of the plane whose normal is `floor_up_body` turned into the world by
/// q_world_body, times the share followed: 0 below `from`, 1 from `from` + `blend`, a smoothstep between.
/// Zero for a normal that is not within 60 deg of up.
Eigen::Vector2d followed_floor_slope(const Eigen::Quaterniond& q_world_body, const Eigen::Vector3d& floor_up_body,
                                     double from, double blend);

/// What happened to a sample offered to the buffer.
enum class ImuInsert { kAppended, kLate, kDuplicate };

class Propagator {
 public:
  /// `imu_velocity`: velocity from the accelerometer between scans (for models that do not integrate it
  /// themselves); otherwise held constant with `acceleration_density` as its noise. `imu_lever_body`: where the
  /// IMU sits in the body frame (T_body_imu's translation): its accelerometer senses that point's motion.
  Propagator(std::unique_ptr<MotionModel> model, const FilterNoiseConfig& noise, const StateConfig& state,
             bool imu_velocity, double gravity_mps2, const Eigen::Vector3d& imu_lever_body = Eigen::Vector3d::Zero());

  /// Inserts a body-frame sample in time order (a late one inside the caller's window is still used).
  ImuInsert insert(const BodyImu& sample);
  const std::vector<BodyImu>& samples() const { return imu_; }
  bool empty() const { return imu_.empty(); }
  TimeNs newest() const { return imu_.empty() ? 0 : imu_.back().t; }
  /// Drops samples older than t, keeping the one in force at t.
  void trim_before(TimeNs t);

  /// Mean of the samples stamped in [t0, t1], the specific force taken to the body origin: less the lever
  /// arm's tangential part (the mean angular acceleration, from the first and last gyro samples, x r) and its
  /// centripetal part (the mean of omega x (omega x r)).
  ImuMean mean(TimeNs t0, TimeNs t1) const;
  /// The sample in force at t (the last one at or before it, or the first); empty buffer: zeros.
  BodyImu at(TimeNs t) const;

  /// Moves the filter from t0 to t1. `hold_position`: the position stays (standstill).
  void propagate(Ukf& ukf, TimeNs t0, TimeNs t1, bool hold_position);
  /// Process noise of an interval of dt seconds over the layout's blocks.
  StateCov process_noise(const StateLayout& layout, double dt_s) const;

  const MotionModel& model() const { return *model_; }
  MotionModel& model() { return *model_; }
  /// Puts `model` in place of the current one (the pipeline's fallback from a model that does not fit the
  /// platform) and returns the old one, which the caller keeps alive while anything still refers to it.
  std::unique_ptr<MotionModel> replace_model(std::unique_ptr<MotionModel> model);
  double gravity_mps2() const { return g_; }
  /// The floor's normal in the body frame (the body's up axis while it stands on the level floor it starts on),
  /// set at initialisation; until then the floor's height does not follow a slope.
  void set_floor_up_body(const Eigen::Vector3d& up_body) { floor_up_body_ = up_body.normalized(); }

 private:
  std::unique_ptr<MotionModel> model_;
  FilterNoiseConfig noise_;
  StateConfig state_;
  bool model_integrates_imu_ = false;  // the model itself takes v from the accelerometer (imu-integration)
  bool imu_velocity_ = false;          // the propagator integrates v for a model that does not
  bool imu_velocity_asked_ = false;    // what the configuration asked for (imu_velocity_ follows the model)
  double g_ = 9.81;
  Eigen::Vector3d lever_ = Eigen::Vector3d::Zero();  // the IMU's position in the body frame
  std::vector<BodyImu> imu_;                         // sorted by time
  Eigen::Vector3d floor_up_body_ = Eigen::Vector3d::Zero();  // zero until set
};

}  // namespace mrio
