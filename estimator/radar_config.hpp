#pragma once
/// The TI mmWave SDK 3.x CLI configuration (.cfg) of an AWR1843-class radar, and the radar quantities
/// derived from it. The same file is uploaded to the chip by the hardware layer and read by the simulator,
/// so it lives in the estimator core, which both depend on.

#include <complex>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "estimator/dataset.hpp"

namespace mrio {

/// One command line of a .cfg as written (comments and blank lines dropped), with its 1-based line number.
struct CfgLine {
  int line = 0;
  std::string text;
};

/// profileCfg: the chirp waveform.
struct ProfileCfg {
  int id = 0;
  double start_freq_ghz = 77.0;    ///< [GHz]
  double idle_time_us = 0.0;       ///< [us]
  double adc_start_time_us = 0.0;  ///< [us]
  double ramp_end_time_us = 0.0;   ///< [us]
  double tx_out_power = 0.0;       ///< back-off code
  double tx_phase_shifter = 0.0;
  double freq_slope_mhz_per_us = 0.0;  ///< [MHz/us]
  double tx_start_time_us = 0.0;       ///< [us]
  int num_adc_samples = 0;
  double dig_out_sample_rate_ksps = 0.0;  ///< [ksps]
  int hpf1 = 0, hpf2 = 0;
  double rx_gain_db = 30.0;  ///< [dB]
};

/// chirpCfg: which TX antennas fire on chirps start..end.
struct ChirpCfg {
  int start = 0, end = 0, profile = 0;
  std::uint32_t tx_mask = 0;
};

/// frameCfg.
struct FrameCfg {
  int chirp_start = 0, chirp_end = 0, num_loops = 1, num_frames = 0;
  double periodicity_ms = 100.0;  ///< [ms]
  int trigger = 1;
  double delay_ms = 0.0;  ///< [ms]
};

/// cfarCfg for one direction.
struct CfarCfg {
  bool present = false;
  int mode = 0;  ///< 0 CA, 1 CAGO, 2 CASO
  int window = 8, guard = 4, noise_div = 3, cyclic = 0;
  double threshold_db = 15.0;  ///< [dB]
  bool peak_grouping = true;
};

/// Virtual antennas the AWR1843's phase compensation has coefficients for (3 TX x 4 RX).
constexpr int kCompVirtualAntennas = 12;

/// compRangeBiasAndRxChanPhase: what the chip subtracts from every range, and the complex coefficient it
/// multiplies each virtual antenna's samples by before angle estimation. Antennas in radar-cube order: the TX
/// of chirp 0, 1, 2 (the shipped .cfgs fire TX1, TX3, TX2), RX 0-3 within each. Unity when not given.
struct RangePhaseCompCfg {
  double range_bias_m = 0.0;  ///< [m]
  std::vector<std::complex<double>> coefficients =
      std::vector<std::complex<double>>(kCompVirtualAntennas, std::complex<double>(1.0, 0.0));
};

/// measureRangeBiasAndRxChanPhase: the chip's own measurement of those coefficients against a corner
/// reflector on boresight at target_distance_m, its peak searched within +-search_window_m.
struct MeasureRangePhaseCfg {
  bool enabled = false;
  double target_distance_m = 1.5;  ///< [m]
  double search_window_m = 0.2;    ///< [m]
};

/// The parsed configuration.
struct RadarConfig {
  std::string name;               ///< file name it was read from
  std::vector<CfgLine> commands;  ///< every command in file order (what the CLI upload sends)
  std::uint32_t rx_mask = 0, tx_mask = 0;
  ProfileCfg profile;
  std::vector<ChirpCfg> chirps;
  FrameCfg frame;
  CfarCfg cfar_range, cfar_doppler;
  int gui_detected_objects = 1;  ///< guiMonitor: 1 points + side info, 2 points only, 0 none
  double aoa_az_min_deg = -90, aoa_az_max_deg = 90, aoa_el_min_deg = -90, aoa_el_max_deg = 90;  ///< aoaFovCfg
  double cfar_range_min_m = 0, cfar_range_max_m = 1e9;     ///< cfarFovCfg direction 0
  double cfar_vel_min_mps = -1e9, cfar_vel_max_mps = 1e9;  ///< cfarFovCfg direction 1
  bool clutter_removal = false;
  bool multi_obj_beamforming = false;
  double multi_obj_threshold = 0.5;
  bool extended_max_velocity = false;
  RangePhaseCompCfg range_phase_comp;
  MeasureRangePhaseCfg measure_range_phase;
};

/// Radar quantities derived from a RadarConfig by TI's formulas (REFERENCE.md section 2).
struct RadarDerived {
  int num_rx = 0, num_tx = 0;                   ///< enabled antennas
  int num_virtual_antennas = 0;                 ///< num_rx * chirps per loop
  int num_azimuth_antennas = 0;                 ///< virtual antennas of the azimuth (non-elevated) TX
  bool has_elevation = false;                   ///< an elevated TX (TX2 on the BOOST) is used
  int chirps_per_loop = 0;                      ///< TDM chirps in one loop (Ntx)
  double bandwidth_adc_hz = 0.0;                ///< sampled sweep bandwidth S * Ns / fs [Hz]
  double range_resolution_m = 0.0;              ///< c fs / (2 S Ns) [m]
  double max_range_m = 0.0;                     ///< c fs / (2 S) [m]
  double max_range_usable_m = 0.0;              ///< 0.9 of that (IF margin, as TI's visualizer quotes) [m]
  double chirp_time_s = 0.0;                    ///< idle + ramp end [s]
  double max_radial_velocity_mps = 0.0;         ///< c / (4 f0 Tc Ntx) [m/s]
  double radial_velocity_resolution_mps = 0.0;  ///< c / (2 f0 Tc Ntx Nl) [m/s]
  double frame_rate_hz = 0.0;                   ///< 1000 / periodicity [Hz]
  double active_frame_time_s = 0.0;             ///< Ntx Nl Tc [s]
  int num_range_bins = 0;                       ///< next power of two of Ns
  int num_doppler_bins = 0;                     ///< next power of two of Nl
  double azimuth_resolution_deg = 0.0;          ///< 2 / N_az rad at boresight, in degrees
  double cfar_threshold_db = 0.0;               ///< range-direction CFAR threshold [dB]
  double wavelength_m = 0.0;                    ///< c / f0 [m]
};

/// Reads a .cfg; throws ParseError "file:line: what" on an unknown command, a wrong argument count, a
/// non-number, or a configuration the chip would refuse (ramp too short for the samples, band outside
/// 76-81 GHz, chirps not covering the frame, TX masks the channel does not enable, ...).
RadarConfig read_radar_cfg(const std::string& path);
RadarConfig read_radar_cfg(std::istream& in, const std::string& name);

/// Checks one CLI command line as the firmware would (name, argument count, values); returns the
/// problem, or nothing when the line is acceptable. Cross-line checks (chirps covering the frame) are
/// left to read_radar_cfg.
std::optional<std::string> check_cfg_command(const std::string& line);

/// The compRangeBiasAndRxChanPhase command line for these values (TI's argument order, 5 decimals).
std::string format_range_phase_comp(const RangePhaseCompCfg& comp);

/// The .cfg text with its compRangeBiasAndRxChanPhase line replaced by `command` (inserted before
/// sensorStart, or appended, when the text has none). Comments and every other line stay as they are.
std::string replace_range_phase_comp(const std::string& cfg_text, const std::string& command);

/// Derives the radar quantities.
RadarDerived derive(const RadarConfig& config);

/// The dataset.yaml radar summary of a configuration.
RadarSummary summarize(const RadarConfig& config, const std::string& model = "AWR1843");

/// Speed of light [m/s].
constexpr double kSpeedOfLight = 299792458.0;

}  // namespace mrio
