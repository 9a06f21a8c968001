#pragma once
/// Live capture from an AWR1843 (CLI + data port) and an Xsens IMU, recorded to a dataset folder as it
/// goes (appended and flushed per frame, so a crash or an unplug loses at most the frame in flight), and a
/// device emulator that serves all three ports on pseudo-terminals from a dataset.

#include <atomic>
#include <cstdio>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>

#include "estimator/dataset.hpp"
#include "estimator/radar_config.hpp"
#include "hardware/emulator.hpp"
#include "hardware/serial_port.hpp"
#include "hardware/tlv.hpp"
#include "hardware/xsens.hpp"

namespace mrio::hw {

/// Appends scans, IMU and barometer samples to a dataset folder, flushing every row group.
class DatasetRecorder {
 public:
  /// Writes dataset.yaml and the CSV headers; throws Error if the folder cannot be written.
  DatasetRecorder(const std::string& dir, const DatasetInfo& info);
  void add_imu(const ImuSample& s);
  void add_scan(const RadarScan& s);
  /// The first one starts baro.csv.
  void add_baro(const BaroSample& s);

 private:
  std::string dir_;
  std::FILE* baro_ = nullptr;
  TimeNs last_baro_ = std::numeric_limits<TimeNs>::min();
  std::FILE* imu_ = nullptr;
  std::FILE* frames_ = nullptr;
  std::FILE* radar_ = nullptr;
  TimeNs last_imu_ = std::numeric_limits<TimeNs>::min(), last_scan_ = std::numeric_limits<TimeNs>::min();
  std::uint64_t last_frame_ = 0;
  bool any_frame_ = false;

 public:
  ~DatasetRecorder();
  DatasetRecorder(const DatasetRecorder&) = delete;
  DatasetRecorder& operator=(const DatasetRecorder&) = delete;
};

/// Serves the radar's CLI and data ports and the IMU's port on ptys; after sensorStart it streams the
/// dataset's scans (TLV frames) and IMU samples (MTData2) paced in real time times `speed`; a dataset's
/// barometer rides along in the IMU's messages (XDI_BaroPressure, whole pascals), as on an MTi-100 or 600.
class DeviceEmulator {
 public:
  DeviceEmulator(Dataset dataset, double speed = 1.0);
  ~DeviceEmulator();
  const std::string& cli_path() const { return cli_.cli_path(); }
  const std::string& data_path() const { return data_.slave_path; }
  const std::string& imu_path() const { return imu_.slave_path; }
  bool finished() const { return finished_; }
  /// The IMU output configuration a client set (empty if it never configured the IMU).
  std::vector<XsensOutput> imu_outputs() const;

 private:
  void stream();
  /// Answers Xbus configuration commands on the IMU port; returns false while the IMU is in config mode.
  bool serve_imu();
  /// The client asked for the barometer (0x3010) or never configured the outputs.
  bool wants_baro() const;
  XsensParser imu_commands_;
  bool imu_measuring_ = true;
  mutable std::mutex imu_mutex_;
  std::vector<XsensOutput> imu_outputs_;
  Dataset ds_;
  double speed_;
  CliEmulator cli_;
  PtyPair data_, imu_;
  std::atomic<bool> running_{true}, finished_{false};
  std::thread thread_;
};

/// What a live session is told.
struct LiveConfig {
  std::string cli_port, data_port, imu_port;  ///< device paths; imu_port may be empty (radar only)
  int cli_baud = 115200, data_baud = 921600, imu_baud = 921600;
  std::string out_dir;
  double duration_s = 0.0;  ///< 0: until stop() or the device goes quiet for idle_timeout_s
  double idle_timeout_s = 2.0;
  /// Configure the IMU (outputs at this rate) before starting; 0 leaves its configuration alone.
  std::uint16_t imu_rate_hz = 200;
  /// Ask the MTi for its barometer too, at this rate (0: not asked; one the device sends anyway is still used).
  std::uint16_t imu_baro_rate_hz = 0;
  /// Stamp IMU samples from their SampleTimeFine moved onto the host clock (true), or by arrival (false).
  bool imu_sensor_clock = true;
};

/// Configures the radar with the .cfg, reads both ports, stamps everything on the host clock (radar time is
/// the reference; IMU samples by their own clock moved onto it), records the dataset, and hands each scan and sample to
/// the callbacks.
struct LiveResult {
  std::size_t scans = 0, imu_samples = 0, baro_samples = 0;
  TlvParserStats radar;
  std::string stop_reason;
  /// Radar-IMU alignment as measured on the host clock: distance from each scan to the IMU sample nearest
  /// to it (the paper's pairing) [s].
  double radar_to_nearest_imu_median_s = 0.0, radar_to_nearest_imu_max_s = 0.0;
  /// Host arrival time minus the IMU's own clock (SampleTimeFine) [s]: median and spread (arrival jitter),
  /// as RMS about the median (counts every scheduling stall) and as 1.4826 x the median absolute deviation
  /// (the typical sample's jitter, which stalls of a busy host barely move but a reader batching samples does).
  double imu_host_minus_sensor_s = 0.0, imu_arrival_jitter_s = 0.0, imu_arrival_jitter_robust_s = 0.0;
};
LiveResult run_live(const LiveConfig& config, const RadarConfig& cfg, const std::atomic<bool>& stop,
                    const std::function<void(const RadarScan&)>& on_scan = {},
                    const std::function<void(const ImuSample&)>& on_imu = {},
                    const std::function<void(const BaroSample&)>& on_baro = {});

}  // namespace mrio::hw
