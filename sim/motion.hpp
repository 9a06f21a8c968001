#pragma once
/// Smooth 6-DoF platform motion for scenarios: motion primitives (straight, arc, turn in place, pause,
/// figure-eight) under a speed profile with acceleration limits, sampled into control points of uniform
/// cubic B-splines for x, y, yaw, the climb of a graded (ramp) segment and the pitch it gives (C2-continuous),
/// plus optional platform vibration in roll, pitch and z.
/// Velocity, acceleration, angular velocity and angular acceleration are exact at any time.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace mrio::sim {

/// One motion primitive.
struct MotionSegment {
  enum class Type { kStraight, kArc, kTurn, kPause };
  Type type = Type::kStraight;
  double length_m = 0.0;    ///< straight: distance [m]
  double radius_m = 0.0;    ///< arc: radius [m]
  double angle_rad = 0.0;   ///< arc, turn: signed heading change, positive to the left [rad]
  double duration_s = 0.0;  ///< pause [s]
  double speed_mps = 0.0;   ///< straight, arc: cruise speed; 0 = the motion's default [m/s]
  double rate_rad_s = 0.0;  ///< turn: yaw rate; 0 = the motion's default [rad/s]
  /// straight, arc: rise per metre of the planar path (a ramp; positive uphill); the body pitches with it
  double grade = 0.0;
};

/// Small periodic platform motion (wheels, footsteps, a hand).
struct VibrationConfig {
  double roll_pitch_amplitude_deg = 0.0;  ///< [deg]
  double z_amplitude_m = 0.0;             ///< [m]
  double frequency_hz = 2.0;              ///< [Hz]
  /// It runs from `start_s` to `end_s` after the motion begins (0: from the start; end_s <= 0: to the end),
  /// faded in and out over `fade_s` each (a quintic smoothstep): a hand sways while its carrier walks and
  /// stops when the sensor is put down [s].
  double start_s = 0.0, end_s = 0.0, fade_s = 1.0;
  bool windowed() const { return start_s > 0.0 || end_s > 0.0; }
};

/// A factor over time and its first two time derivatives.
struct Envelope {
  double e = 1.0, de = 0.0, dde = 0.0;
};
/// The vibration's envelope at time t of a motion lasting duration_s (1 outside any fade when not windowed).
Envelope vibration_envelope(const VibrationConfig& vibration, double t, double duration_s);

/// Everything that defines the motion.
struct MotionConfig {
  Eigen::Vector2d start_xy = Eigen::Vector2d::Zero();  ///< start position in world [m]
  double start_yaw_rad = 0.0;                          ///< start heading [rad]
  double height_m = 0.3;                               ///< body origin height above z = 0 [m]
  double speed_mps = 0.5;                              ///< default cruise speed [m/s]
  double max_accel_mps2 = 0.5;                         ///< speed changes no faster than this [m/s^2]
  double turn_rate_rad_s = 0.4;                        ///< default turn-in-place rate [rad/s]
  double max_yaw_accel_rad_s2 = 0.8;                   ///< yaw rate changes no faster than this [rad/s^2]
  double knot_interval_s = 0.1;                        ///< B-spline knot spacing [s]
  double rest_s = 1.0;                                 ///< standing still before and after [s]
  std::vector<MotionSegment> segments;
  VibrationConfig vibration;
};

/// The platform's full kinematic state at one time.
struct MotionState {
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();     ///< body origin velocity [m/s]
  Eigen::Vector3d a_world = Eigen::Vector3d::Zero();     ///< body origin acceleration [m/s^2]
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  ///< angular velocity in body [rad/s]
  Eigen::Vector3d alpha_body = Eigen::Vector3d::Zero();  ///< angular acceleration in body [rad/s^2]
};

/// The trajectory: evaluate at any time in [0, duration].
class MotionTrajectory {
 public:
  using Knot = Eigen::Matrix<double, 5, 1>;  ///< a spline control point: x, y, unwrapped yaw, climb, its pitch

  /// Plans and splines the motion. Throws Error on an impossible primitive (zero radius, no segments...).
  explicit MotionTrajectory(const MotionConfig& config);

  double duration_s() const { return duration_s_; }
  /// State at t seconds from the start (clamped to [0, duration]).
  MotionState state(double t_s) const;
  /// Length of the planar path [m], integrated from the spline (a ramp's climb not counted).
  double path_length_m() const { return path_length_m_; }
  const MotionConfig& config() const { return config_; }

 private:
  struct Planar {
    Knot p, dp, ddp;  // the spline and its time derivatives
  };
  Planar planar(double t_s) const;

  MotionConfig config_;
  std::vector<Knot> control_;
  double duration_s_ = 0.0;
  double path_length_m_ = 0.0;
};

}  // namespace mrio::sim
