#pragma once
/// Sensor data types of milli-rio. Frame conventions (written down once, see README "Frames"):
/// radar frame x forward, y left, z up; body frame is the IMU-carrying platform frame, x forward, y left,
/// z up; world frame z up (gravity along -z). T_a_b maps coordinates in frame b into frame a.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "estimator/time.hpp"

namespace mrio {

/// One IMU reading, in the IMU's own (sensor) frame.
struct ImuSample {
  TimeNs t = 0;                                     ///< sample time [ns]
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< angular rate omega_imu [rad/s]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< specific force f_imu [m/s^2]
};

/// One barometer reading: the static air pressure at the sensor.
struct BaroSample {
  TimeNs t = 0;              ///< sample time [ns]
  double pressure_pa = 0.0;  ///< [Pa]
  /// A pressure a barometer can read: finite and positive.
  bool valid() const { return std::isfinite(pressure_pa) && pressure_pa > 0.0; }
  bool operator==(const BaroSample&) const = default;
};

/// Where a simulated detection came from.
enum class SourceKind : std::uint8_t {
  kDirect,     ///< a real scatterer on the line of sight
  kMultipath,  ///< a specular bounce ghost (appears at half the total path length)
  kSidelobe,   ///< an angle-sidelobe ghost of a strong reflector
  kNoise,      ///< a CFAR false alarm
  kNearField,  ///< TX-RX leakage or a mount/radome return: fixed to the radar, zero Doppler, under 0.5 m
  kActor,      ///< a moving object of the scene (a walking person): its surface_id is the actor's index
};

/// Canonical lower-case name ("direct", "multipath", "sidelobe", "noise", "near_field", "actor").
std::string_view to_string(SourceKind kind);
/// Parses a canonical name; nullopt if it is none of them.
std::optional<SourceKind> parse_source_kind(std::string_view name);

/// Simulation truth of one detection.
struct DetectionTruth {
  SourceKind source = SourceKind::kDirect;  ///< what produced the point
  std::int32_t surface_id = -1;             ///< scene surface it came from (an actor: its index); -1 for none (noise)
  bool operator==(const DetectionTruth&) const = default;
};

/// One radar detection, in the radar frame (x forward, y left, z up).
struct RadarDetection {
  Eigen::Vector3d p_radar = Eigen::Vector3d::Zero();  ///< position [m]
  double doppler_mps = 0.0;                           ///< radial velocity, positive moving away [m/s]
  double snr_db = 0.0;                                ///< signal-to-noise ratio [dB]
  double noise_db = 0.0;                              ///< noise floor at the detection [dB]
  std::optional<DetectionTruth> truth;                ///< present for simulated data only
};

/// All detections of one radar frame.
struct RadarScan {
  TimeNs t = 0;                            ///< frame time [ns]
  std::uint64_t frame = 0;                 ///< frame number as counted by the sensor
  std::vector<RadarDetection> detections;  ///< may be empty: real chips emit empty frames
};

/// Rigid mounting of the sensors on the body (platform) frame.
struct RigExtrinsics {
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();  ///< radar frame -> body frame
  Eigen::Isometry3d T_body_imu = Eigen::Isometry3d::Identity();    ///< IMU frame -> body frame
};

}  // namespace mrio
