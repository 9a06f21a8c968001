#pragma once
/// The AWR1843's range-bias and RX-channel phase calibration (the SDK's measureRangeBiasAndRxChanPhase), run
/// on a simulated device: a corner reflector on boresight at a known distance in an absorber-lined room, the
/// zero-Doppler peak found within the search window, and per virtual antenna the coefficient that undoes its
/// phase and gain mismatch (TI's rule: the conjugate over the squared magnitude, scaled by the smallest
/// magnitude, so no coefficient exceeds 1). The result is the compRangeBiasAndRxChanPhase line a user pastes
/// into the .cfg, which the simulator then applies exactly as the chip does.

#include <cstdint>

#include "estimator/radar_config.hpp"
#include "sim/radar_sim.hpp"
#include "sim/scene.hpp"

namespace mrio::sim {

/// How the measurement is set up.
struct PhaseCalibrationSetup {
  double target_distance_m = 1.5;    ///< where the reflector is meant to be, on boresight [m]
  double search_window_m = 0.2;      ///< the peak is searched within +-this of the target distance [m]
  double reflector_rcs_dbsm = 10.0;  ///< a trihedral of ~8 cm edges at 77 GHz [dBsm]
  double placement_sigma_m = 0.01;   ///< how far off (per axis) a tape and a laser put the reflector [m]
  int frames = 32;                   ///< frames averaged
  std::uint64_t seed = 1;            ///< draws the placement error and the measurement noise
};

struct PhaseCalibrationResult {
  RangePhaseCompCfg comp;                                     ///< what the chip would print
  Eigen::Vector3d reflector_radar = Eigen::Vector3d::Zero();  ///< where the reflector really was [m]
  double peak_range_m = 0.0;                                  ///< measured range of the peak (power centroid) [m]
  double peak_snr_db = 0.0;                                   ///< per antenna, of the averaged peak [dB]
  double mismatch_rms_deg = 0.0;                              ///< device phase mismatch, common phase removed [deg]
  double residual_rms_deg = 0.0;  ///< mismatch times coefficient, common phase removed [deg]
};

/// An absorber-lined room (one -30 dB backdrop 3 m behind the reflector) holding one point reflector at
/// `reflector` (world frame = radar frame at the identity pose): the measurement's setup.
Scene reflector_room(const Eigen::Vector3f& reflector, float rcs_m2);

/// Measures the coefficients of the device that `radar` (with its device_seed, or `run_seed` when that is 0)
/// simulates, with the configuration `cfg`. The measurement runs with unity compensation, as TI's procedure
/// asks. Throws Error when no peak stands out within the search window.
PhaseCalibrationResult measure_range_bias_and_phase(const RadarConfig& cfg, const RadarSimConfig& radar,
                                                    std::uint64_t run_seed, const PhaseCalibrationSetup& setup);

}  // namespace mrio::sim
