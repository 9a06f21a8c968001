#pragma once
/// The milli-rio dataset folder: dataset.yaml, imu.csv, radar_frames.csv, radar.csv, and baro.csv when the
/// platform has a barometer, groundtruth.tum when ground truth exists. Format described in docs/dataset-format.md.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "estimator/trajectory.hpp"
#include "estimator/types.hpp"

namespace mrio {

constexpr int kDatasetFormatVersion = 1;

/// Kalibr-style continuous-time IMU noise (imu.yaml keys).
struct ImuNoise {
  double update_rate_hz = 200.0;             ///< sample rate [Hz]
  double gyroscope_noise_density = 0.0;      ///< [rad/s/sqrt(Hz)]
  double gyroscope_random_walk = 0.0;        ///< [rad/s^2/sqrt(Hz)]
  double accelerometer_noise_density = 0.0;  ///< [m/s^2/sqrt(Hz)]
  double accelerometer_random_walk = 0.0;    ///< [m/s^3/sqrt(Hz)]
  bool operator==(const ImuNoise&) const = default;
};

/// The radar as configured, summarised from its .cfg (0 where unknown).
struct RadarSummary {
  std::string model;                            ///< e.g. "AWR1843"
  std::string config;                           ///< name of the .cfg the chip ran
  double frame_rate_hz = 0.0;                   ///< [Hz]
  double range_resolution_m = 0.0;              ///< [m]
  double max_range_m = 0.0;                     ///< [m]
  double radial_velocity_resolution_mps = 0.0;  ///< [m/s]
  double max_radial_velocity_mps = 0.0;         ///< [m/s]
  double azimuth_fov_deg = 0.0;                 ///< full field of view [deg]
  double elevation_fov_deg = 0.0;               ///< full field of view [deg]
  bool operator==(const RadarSummary&) const = default;
};

/// Contents of dataset.yaml.
struct DatasetInfo {
  int format_version = kDatasetFormatVersion;
  std::string source = "simulation";  ///< "simulation", "recording" or "live"
  RigExtrinsics rig;                  ///< sensor mounting on the body frame
  RadarSummary radar;
  ImuNoise imu;
  std::map<std::string, std::string> provenance;  ///< free-form: tool version, scenario, seed, device, date...
};

/// A whole dataset in memory.
struct Dataset {
  DatasetInfo info;
  std::vector<ImuSample> imu;             ///< strictly increasing time
  std::vector<RadarScan> radar;           ///< strictly increasing time and frame number
  std::vector<BaroSample> baro;           ///< strictly increasing time; empty without a barometer
  std::optional<Trajectory> groundtruth;  ///< T_world_body, when known
};

/// Reads and validates a dataset folder. Throws ParseError "file:line: what" on the first bad row
/// (or Error listing every bad key of dataset.yaml).
Dataset read_dataset(const std::string& dir);

/// The radar's Doppler bin [m/s]: dataset.yaml's radial velocity resolution, else the data's own step (a ROS bag
/// carries no .cfg, but the chip reports whole bins: the smallest non-zero |Doppler|, when every other is a
/// whole multiple of it to 1%), else NaN. `inferred`, when given, says whether it came from the data.
double doppler_bin_mps(const Dataset& dataset, bool* inferred = nullptr);

/// The radar's range step [m]: dataset.yaml's range resolution, else the data's own (the chip reports whole range
/// bins, less a constant bias: the smallest gap between the distinct ranges its points read, when nearly every
/// gap is a whole multiple of it to 2%), else NaN. `inferred`, when given, says whether it came from the data.
double range_step_m(const Dataset& dataset, bool* inferred = nullptr);

/// What repair_dataset_tail() removed.
struct DatasetRepair {
  std::size_t imu_bytes_cut = 0, frames_bytes_cut = 0, radar_bytes_cut = 0, baro_bytes_cut = 0;  ///< partial last lines
  std::size_t orphan_detections = 0;  ///< detection rows of the frame in flight (no frame row vouches for them)
  bool changed() const {
    return imu_bytes_cut + frames_bytes_cut + radar_bytes_cut + baro_bytes_cut + orphan_detections > 0;
  }
};

/// Repairs a recording cut mid-write (crash, unplug, power loss) in place: drops a partial last line of
/// each CSV and the trailing detection rows of a frame whose radar_frames.csv row was never written, the
/// only data a recorder flushing per frame can lose. Nothing before the cut is touched. Throws Error when
/// a file cannot be read or written.
DatasetRepair repair_dataset_tail(const std::string& dir);

/// Reads only dataset.yaml.
DatasetInfo read_dataset_info(const std::string& path);

/// Writes a dataset folder (created if missing); files are overwritten. Throws Error when the dataset
/// is inconsistent (time not increasing, truth present on some detections only, non-finite values).
void write_dataset(const std::string& dir, const Dataset& dataset);

/// Reads a Kalibr imu.yaml (the IMU description kalibr_calibrate_imu_camera takes, as allan_variance_ros
/// writes it): update_rate [Hz] and the four continuous-time densities, at the top level or under one
/// `imu0:` (Kalibr's results files); other Kalibr keys (rostopic, T_i_b, model, time_offset) are ignored.
/// Throws Error naming file, line and key for a missing, non-numeric or negative value.
ImuNoise read_kalibr_imu(const std::string& path);
/// Writes `noise` as a Kalibr imu.yaml (flat, with `rostopic`); read_kalibr_imu reads it back exactly.
void write_kalibr_imu(const std::string& path, const ImuNoise& noise, const std::string& rostopic = "/imu0");

/// Row writers of imu.csv, radar_frames.csv and radar.csv (for recorders that append as data arrives).
void append_imu_row(std::string& out, const ImuSample& sample);
void append_frame_row(std::string& out, const RadarScan& scan);
void append_detection_rows(std::string& out, const RadarScan& scan, bool with_truth);
void append_baro_row(std::string& out, const BaroSample& sample);

/// The header row of baro.csv.
extern const char* const kBaroCsvHeader;

/// The EuRoC imu.csv header row our files carry.
extern const char* const kImuCsvHeader;

}  // namespace mrio
