#pragma once
/// Standstill: when (nearly) every point of a scan has zero Doppler and the IMU agrees (no horizontal
/// acceleration, no yaw rate), the position holds through the prediction, and the filter takes a
/// zero-velocity update (body velocity 0) and a zero-yaw-rate update (the heading's rate over the interval,
/// the gyro integrated through it, is its bias). They hold the pose while registration against a young map would wander,
/// and the last observes the yaw-rate bias, which nothing else does. Turning in place (the same zero Doppler and
/// no horizontal acceleration, but the gyro turning) holds the position and takes the zero-velocity update
/// alone.

#include "estimator/updaters/updater.hpp"

namespace mrio {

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
  /// Zero Doppler while the gyro turns faster than max_yaw_rate_radps is a turn in place: the radar's lever
  /// arm is too short for its speed to leave the zero bin, so the body stands while it turns.
  bool turn_in_place = true;
};

/// What a scan and its interval's IMU say of the platform.
enum class Stillness { kMoving, kStandstill, kTurningInPlace };

/// True when at least min_points points of the scan pass min_snr_db and min_fraction of them show no Doppler.
bool shows_standstill(const RadarScan& scan, const StandstillConfig& config);

/// The heading's mean rate over [t0, t1] of a body whose attitude is q_start at t0 and whose gyro (less b_g) turns
/// it through the samples: (heading at t1 - heading at t0) / (t1 - t0), the heading being the body x axis'
/// azimuth about world-vertical [rad/s]. A body that rolls and pitches without turning (a hand's sway) has a
/// world-vertical rate (-d roll/dt sin pitch for ZYX angles: 0.016 rad/s at 2 deg and 1.8 Hz) but no heading
/// rate; the gyro's bias shows in the heading rate alone.
double heading_rate(const Eigen::Quaterniond& q_start, const Eigen::Vector3d& b_g, const std::vector<BodyImu>& imu,
                    TimeNs t0, TimeNs t1);

class StandstillUpdater : public Updater {
 public:
  /// `gyro_noise_density` [rad/s/sqrt(Hz)]: the white noise of the interval's mean rate.
  StandstillUpdater(const StandstillConfig& config, double gyro_noise_density)
      : config_(config), gyro_noise_density_(gyro_noise_density) {}
  std::string_view name() const override { return "standstill"; }
  /// What the scan and the IMU over its interval (with the filter's mean state) show. A start from rest shows
  /// no Doppler until the speed passes half a Doppler bin (0.14 m/s on the shipped .cfg, 0.3 s into a
  /// 0.5 m/s^2 start), so the accelerometer must agree; turning in place shows no Doppler either (the radar's
  /// lever arm is short), so the gyro tells standstill (yaw rate under max_yaw_rate_radps) from a turn in
  /// place (above it, with turn_in_place on).
  /// With the interval's samples (`samples`, covering [t0, t1]) the yaw rate is the heading rate over it;
  /// without them, the mean rate about world-vertical.
  Stillness classify(const RadarScan& scan, const ImuMean& imu, const NavState& mean, double gravity_mps2,
                     const std::vector<BodyImu>* samples = nullptr, TimeNs t0 = 0, TimeNs t1 = 0) const;
  /// On a standstill scan (ctx.standstill): zero velocity, then the yaw rate as the gyro's bias (the heading
  /// rate over the interval where ctx.imu has its samples, else the mean rate about world-vertical). The result
  /// is the zero-velocity update's acceptance, with the two innovations' NIS summed (3 + 1 dof: the joint
  /// NIS of independent measurements taken in sequence). Turning in place (ctx.turning_in_place): the
  /// zero-velocity update alone.
  UpdaterResult update(Ukf& ukf, const ScanContext& ctx) override;

 private:
  StandstillConfig config_;
  double gyro_noise_density_;
};

}  // namespace mrio
