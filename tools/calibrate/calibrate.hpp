#pragma once
/// Radar-to-body extrinsic calibration (the paper's hand-eye step): radar-only odometry in the radar frame
/// (scan-to-map registration with a constant-velocity guess, no IMU and no extrinsic involved), the
/// radar-IMU time offset from angular speed, and OpenCV's calibrateHandEye (Horaud) between that odometry
/// and a reference body trajectory (ground truth, or IMU-integrated). OpenCV stays in calibrate.cpp.

#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/scan_matcher.hpp"
#include "estimator/trajectory.hpp"

namespace mrio::calib {

/// Radar poses T_odom_radar, one per scan, from registration alone.
Trajectory radar_odometry(const Dataset& dataset, const MatcherConfig& matcher, double min_snr_db = 10.0);

/// Body angular speed |omega| [rad/s] at time t from a trajectory (central difference over +-h).
double angular_speed(const Trajectory& trajectory, TimeNs t, TimeNs h);

struct TimeOffsetResult {
  double offset_s = 0.0;     ///< radar stamps minus reference time: add -offset to radar stamps
  double correlation = 0.0;  ///< normalised cross-correlation at the offset
};
/// The shift of the radar odometry's angular speed that best matches the reference's (IMU gyro or ground
/// truth), searched over +-max_offset_s in steps of step_s, refined by a parabola.
TimeOffsetResult estimate_time_offset(const Trajectory& radar, const std::vector<ImuSample>& imu, double max_offset_s,
                                      double step_s);

struct HandEyeConfig {
  double window_s = 2.0;          ///< poses per OpenCV call span this long (odometry drift stays small)
  double pose_spacing_s = 0.2;    ///< one pose every this long inside a window
  double min_rotation_deg = 2.0;  ///< windows turning less than this are skipped (no information)
};

struct HandEyeResult {
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
  int windows = 0;                    ///< OpenCV calls averaged
  int poses = 0;                      ///< poses used in all
  double rotation_spread_deg = 0.0;   ///< RMS angle of the per-window rotations about their mean
  double translation_spread_m = 0.0;  ///< RMS distance of the per-window translations from their median
};

/// Hand-eye calibration between a reference body trajectory (T_world_body) and the radar odometry
/// (T_odom_radar, on the same clock): OpenCV calibrateHandEye with CALIB_HAND_EYE_HORAUD on each window,
/// then the rotation mean and the component-wise median of the translations. Throws Error when no window
/// has enough rotation.
HandEyeResult hand_eye(const Trajectory& body, const Trajectory& radar, const HandEyeConfig& config = {});

/// Doppler calibration: every scan's ego-velocity v_r (RANSAC over its radial velocities, radar frame)
/// against the reference body motion at the same instant, v_r = R_br^T (v_b + omega_b x t_br). Weighted
/// Gauss-Newton on SO(3) x R^3, started from alternating Kabsch / linear least squares, with outlier
/// rejection; the time offset is the shift of the radar stamps that minimises the horizontal residual. Needs no radar
/// odometry and no extrinsic guess. Rotation needs two non-parallel body velocities (turns); the lever arm needs
/// angular velocity about two axes (turns and tilting).
struct DopplerCalibConfig {
  double max_offset_s = 0.05;  ///< time offsets searched: +-this
  double offset_step_s = 0.002;
  double min_speed_mps = 0.05;  ///< scans slower than this carry no direction
  int iterations = 15;
  /// RANSAC inlier band of the per-scan ego-velocity [m/s]; 0: max(0.1, 0.7 x the dataset's Doppler bin),
  /// or the pipeline's when the dataset gives no bin.
  /// The pipeline's 0.2 m/s suits 0.285 m/s bins; with 0.071 m/s bins it lets angle-corrupted points in
  /// (0.95 against 0.48 deg on the tilting figure-eight with a perfect array).
  double inlier_threshold_mps = 0.0;
  /// Weight each scan by its ego-velocity's inverse covariance. Off by default: on the simulated AWR1843
  /// the RANSAC covariance understates the vertical error (a bias from the coarse elevation), and the
  /// weighted fit tilts further (15.7 deg against 7.9 deg on cal_lab_figure_eight_tilt).
  bool covariance_weights = false;
};
struct DopplerCalibResult {
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
  double time_offset_s = 0.0;  ///< radar stamp minus reference time
  int scans = 0;               ///< used (valid ego-velocity, fast enough, not rejected)
  double residual_rms_mps = 0.0;
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();  ///< [rot x y z rad, t x y z m]
};
DopplerCalibResult doppler_calibration(const Dataset& dataset, const Trajectory& body,
                                       const DopplerCalibConfig& config = {});

}  // namespace mrio::calib
