#pragma once
/// One updater per measurement (OpenVINS' Updater*, PX4 ekf2's fusion steps): each owns its measurement
/// model, its config (with units), its gate, and returns one UpdaterResult per scan, so that a run can say
/// which measurement disagreed, and when.

#include <limits>
#include <optional>
#include <string_view>

#include "estimator/doppler.hpp"
#include "estimator/propagator.hpp"
#include "estimator/types.hpp"
#include "estimator/ukf.hpp"

namespace mrio {

/// The outcome of one updater on one scan.
struct UpdaterResult {
  std::string_view name;      ///< the updater's name
  bool attempted = false;     ///< it had a measurement this scan (false: nothing to do, e.g. not standstill)
  bool accepted = false;      ///< the filter took it
  double nis = std::numeric_limits<double>::quiet_NaN();  ///< innovation' S^-1 innovation (NaN: none formed)
  int dof = 0;                ///< measurement dimension
  std::string_view reason;    ///< why an attempted update was refused ("gated", "numerical", ...); empty otherwise
  /// Why and how the measurement was formed another way this scan (registration: a wider association gate or all
  /// points instead of the associated ones, "too few associated points: all points" and the like); empty when
  /// it was not.
  std::string_view fallback;
};

/// A filter interval's barometer samples, reduced to one height.
struct BaroMean {
  double height_m = 0.0;  ///< mean barometric height, on the filter's height scale [m]
  TimeNs t = 0;           ///< mean sample time (IMU clock) [ns]
  int n = 0;              ///< samples averaged
};

/// What one scan offers the updaters, gathered once by the pipeline.
struct ScanContext {
  const RadarScan* scan = nullptr;  ///< the scan, in the radar frame
  TimeNs t0 = 0, t1 = 0;            ///< the filter's interval on the IMU clock (t1: the scan's IMU time) [ns]
  double time_offset_s = 0.0;       ///< the radar-IMU time offset t1 was computed with [s]
  ImuMean imu_mean;                 ///< over [t0, t1]
  /// The propagator's body-frame samples (covering [t0, t1]; null where a caller has none): what a measurement
  /// that needs the rotation over the interval, not only the mean rate, integrates.
  const std::vector<BodyImu>* imu = nullptr;
  BodyImu imu_now;                  ///< the sample in force at t1 (body frame)
  double gravity_mps2 = 9.81;       ///< [m/s^2]
  bool standstill = false;          ///< the standstill detector's decision for this scan
  bool turning_in_place = false;    ///< its other decision: zero Doppler while the gyro turns
  Eigen::Isometry3d T_world_body_prev = Eigen::Isometry3d::Identity();  ///< the filter's pose at t0
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();       ///< the extrinsic mean at t1
  /// The scan's Doppler ego-velocity, estimated once when an updater or the motion check needs it.
  std::optional<EgoVelocityResult> ego;
  /// The rate of the body-frame velocity (d v_body / dt: the platform's acceleration less the turn's centripetal
  /// part, which the gravity update models on its own), from the filter's velocities a window apart (the later
  /// at t0), when the gravity update asks for it and the run is that old [m/s^2].
  std::optional<Eigen::Vector3d> velocity_rate_body;
  /// The barometer's samples over (t0, t1], when the pipeline has a barometer and its reference.
  std::optional<BaroMean> baro;
  /// The motion model rides on its floor (a ground platform; false after a fallback to strapdown).
  bool rides_on_floor = false;
};

/// The base of every updater.
class Updater {
 public:
  virtual ~Updater() = default;
  virtual std::string_view name() const = 0;
  /// Tries this scan's measurement on the filter.
  virtual UpdaterResult update(Ukf& ukf, const ScanContext& ctx) = 0;
};

/// The state a sigma point implies at the scan's true time: with the time offset estimated, a sigma point
/// whose offset differs from the one the propagation used sits (its offset - the used one) seconds later.
NavState at_scan_time(const NavState& x, const ScanContext& ctx);

/// An UpdaterResult from the filter's UpdateResult ("gated" or "numerical" when refused).
UpdaterResult result_of(std::string_view name, const UpdateResult& u);
/// Nothing to do this scan (no measurement: not standstill, no IMU samples, no model prediction).
UpdaterResult not_attempted(std::string_view name);
/// An attempted update refused before reaching the filter (e.g. "no estimate", "not converged").
UpdaterResult refused(std::string_view name, std::string_view reason);

}  // namespace mrio
