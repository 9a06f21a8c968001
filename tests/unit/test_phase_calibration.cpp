// The range-bias and RX-channel phase calibration of the simulated AWR1843: the device's mismatch is a
// property of the radar (device_seed), the measurement finds coefficients that undo it, and the simulator
// applies a .cfg's coefficients the way the chip does, so compensated angles are right again.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "estimator/error.hpp"
#include "sim/phase_calibration.hpp"
#include "sim/raycaster.hpp"
#include "tests/support/reflector_shots.hpp"

namespace mrio::sim {
namespace {

const std::string kCfg = std::string(MRIO_SOURCE_DIR) + "/hardware/configs/awr1843_calibration_fine_doppler.cfg";
constexpr double kPi = 3.14159265358979323846;

RadarSimConfig mismatched_radar(double rms_deg, std::uint64_t device) {
  RadarSimConfig r;
  r.array_phase_error_deg = rms_deg;
  r.device_seed = device;
  r.phenomena.false_alarms = false;
  r.phenomena.fluctuation = false;
  return r;
}

/// Mean angle [deg] between the reflector's true direction and the strongest detection near its range.
double mean_direction_error_deg(const RadarConfig& cfg, const RadarSimConfig& radar, const Eigen::Vector3f& p) {
  const std::vector<Eigen::Vector3d> shots = test::reflector_shots(cfg, radar, p, 20);
  double sum = 0.0;
  for (const Eigen::Vector3d& u : shots)
    sum += std::acos(std::clamp(u.dot(p.cast<double>().normalized()), -1.0, 1.0)) * 180.0 / kPi;
  EXPECT_GT(shots.size(), 15u);
  return sum / std::max<double>(static_cast<double>(shots.size()), 1.0);
}

TEST(PhaseCalibration, TheMismatchBelongsToTheDeviceNotToTheRun) {
  const RadarConfig cfg = read_radar_cfg(kCfg);
  const Scene scene = reflector_room({3.0f, 0.0f, 0.0f}, 10.0f);
  const RayCaster caster(scene);
  const RadarSimulator a(scene, caster, cfg, mismatched_radar(6.0, 42), 1),
      b(scene, caster, cfg, mismatched_radar(6.0, 42), 2);
  const RadarSimulator c(scene, caster, cfg, mismatched_radar(6.0, 43), 1);
  const RadarSimulator d(scene, caster, cfg, mismatched_radar(6.0, 0), 1),
      e(scene, caster, cfg, mismatched_radar(6.0, 0), 2);
  EXPECT_EQ(a.antenna_mismatch(), b.antenna_mismatch());  // same radar, other run
  EXPECT_NE(a.antenna_mismatch(), c.antenna_mismatch());  // another radar
  EXPECT_NE(d.antenna_mismatch(), e.antenna_mismatch());  // no device seed: the run's seed draws it
}

TEST(PhaseCalibration, CoefficientsUndoTheMismatch) {
  const RadarConfig cfg = read_radar_cfg(kCfg);
  PhaseCalibrationSetup setup;
  setup.placement_sigma_m = 0.0;  // the reflector exactly on boresight at the target distance
  const PhaseCalibrationResult r = measure_range_bias_and_phase(cfg, mismatched_radar(15.0, 7), 1, setup);
  EXPECT_GT(r.mismatch_rms_deg, 8.0);
  EXPECT_LT(r.residual_rms_deg, 0.3);
  EXPECT_GT(r.peak_snr_db, 50.0);
  // No range bias in the simulated device: what is measured is the interpolation error, under 1 cm.
  EXPECT_LT(std::fabs(r.comp.range_bias_m), 0.01);
  double max_mag = 0.0;
  for (const auto& k : r.comp.coefficients) max_mag = std::max(max_mag, std::abs(k));
  EXPECT_LE(max_mag, 1.0 + 1e-5);  // TI's scaling: the weakest antenna gets 1
  EXPECT_GT(max_mag, 0.99);
}

TEST(PhaseCalibration, CompensatedAnglesAreRightAgain) {
  RadarConfig cfg = read_radar_cfg(kCfg);
  const RadarSimConfig radar = mismatched_radar(15.0, 7);
  PhaseCalibrationSetup setup;
  setup.placement_sigma_m = 0.0;
  const PhaseCalibrationResult r = measure_range_bias_and_phase(cfg, radar, 1, setup);
  // A reflector off boresight in azimuth and elevation, at another range than the calibration's.
  const Eigen::Vector3f p =
      4.0f * Eigen::Vector3f(std::cos(0.15f) * std::cos(0.4f), std::cos(0.15f) * std::sin(0.4f), std::sin(0.15f));
  RadarSimConfig perfect = radar;
  perfect.array_phase_error_deg = 0.0;
  const double ideal = mean_direction_error_deg(cfg, perfect, p);
  const double uncompensated = mean_direction_error_deg(cfg, radar, p);
  cfg.range_phase_comp = r.comp;
  const double compensated = mean_direction_error_deg(cfg, radar, p);
  RecordProperty("ideal_deg", std::to_string(ideal));
  RecordProperty("uncompensated_deg", std::to_string(uncompensated));
  RecordProperty("compensated_deg", std::to_string(compensated));
  EXPECT_GT(uncompensated, ideal + 1.0);
  EXPECT_LT(compensated, ideal + 0.3);
}

TEST(PhaseCalibration, NoReflectorInTheWindowIsAnError) {
  const RadarConfig cfg = read_radar_cfg(kCfg);
  PhaseCalibrationSetup setup;
  setup.target_distance_m = 40.0;  // beyond the configuration's 22.5 m
  EXPECT_THROW(measure_range_bias_and_phase(cfg, mismatched_radar(6.0, 7), 1, setup), Error);
}

}  // namespace
}  // namespace mrio::sim
