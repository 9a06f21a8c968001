// Extrinsic calibration on the shipped calibration scenarios (label: scenario): the Doppler method on the
// tilting figure-eight with the phase-calibrated radar meets 1 deg / 2 cm, the shipped compensated .cfgs are
// what `mrio phase-calibrate` measures for that radar, and the filter's online time offset and extrinsic
// converge on the calibration dance.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/runner.hpp"
#include "sim/phase_calibration.hpp"
#include "sim/scenario.hpp"
#include "tools/calibrate/calibrate.hpp"

namespace mrio {
namespace {

const std::string kDir = std::string(MRIO_SOURCE_DIR) + "/scenarios/calibration/";

struct CalibError {
  double rotation_deg = 0.0, translation_m = 0.0, offset_s = 0.0;
};

CalibError doppler_error(const std::string& name) {
  const sim::Scenario s = sim::load_scenario(kDir + name + ".yaml");
  const Dataset ds = sim::simulate(s, 2).dataset;
  const calib::DopplerCalibResult r = calib::doppler_calibration(ds, *ds.groundtruth);
  const Eigen::Isometry3d& T = s.rig.T_body_radar;
  CalibError e;
  e.rotation_deg = Eigen::AngleAxisd(T.linear().transpose() * r.T_body_radar.linear()).angle() * 180.0 / M_PI;
  e.translation_m = (r.T_body_radar.translation() - T.translation()).norm();
  e.offset_s = r.time_offset_s - s.radar.time_offset_s;
  std::printf("%s: rotation %.3f deg, translation %.2f cm, time offset error %.1f ms\n", name.c_str(), e.rotation_deg,
              100 * e.translation_m, 1e3 * e.offset_s);
  return e;
}

TEST(CalibrationScenario, PhaseCalibratedRadarRecoversTheExtrinsicWithin1DegAnd2Cm) {
  const CalibError cal = doppler_error("cal_lab_figure_eight_tilt_phasecal");
  EXPECT_LT(cal.rotation_deg, 1.0);
  EXPECT_LT(cal.translation_m, 0.02);
  EXPECT_LT(std::fabs(cal.offset_s), 0.01);
  // The same radar without its phase calibration: the mismatch bends elevation, and that reads as pitch.
  const CalibError raw = doppler_error("cal_lab_figure_eight_tilt");
  EXPECT_GT(raw.rotation_deg, cal.rotation_deg + 0.5);
}

TEST(CalibrationScenario, ShippedCompensationIsWhatPhaseCalibrateMeasures) {
  const sim::Scenario raw = sim::load_scenario(kDir + "cal_lab_figure_eight_tilt.yaml");
  const sim::Scenario cal = sim::load_scenario(kDir + "cal_lab_figure_eight_tilt_phasecal.yaml");
  ASSERT_EQ(raw.radar.device_seed, cal.radar.device_seed);
  const RadarConfig cfg = read_radar_cfg(raw.radar_config_file);
  const sim::PhaseCalibrationResult r =
      sim::measure_range_bias_and_phase(cfg, raw.radar, raw.seed, sim::PhaseCalibrationSetup{});
  const RadarConfig shipped = read_radar_cfg(cal.radar_config_file);
  EXPECT_NEAR(shipped.range_phase_comp.range_bias_m, r.comp.range_bias_m, 1e-9);
  for (std::size_t k = 0; k < r.comp.coefficients.size(); ++k)
    EXPECT_NEAR(std::abs(shipped.range_phase_comp.coefficients[k] - r.comp.coefficients[k]), 0.0, 1e-9) << k;
  EXPECT_GT(r.mismatch_rms_deg, 4.0);
  EXPECT_LT(r.residual_rms_deg, 2.5);  // what is left: the reflector placed 1 cm off
}

TEST(CalibrationScenario, OnlineTimeOffsetAndExtrinsicConvergeOnTheDance) {
  // The filter starts from 0 ms (the truth is 15 ms) and a mount yawed 2 deg off, with the settings of
  // pipeline/online_calibration.yaml, and must end within 2 ms and 0.5 deg (issue 14) in every variant that
  // reads the radar.
  const sim::Scenario s = sim::load_scenario(kDir + "cal_lab_dance.yaml");
  const Dataset ds = sim::simulate(s, 2).dataset;
  Calibration start;
  start.T_body_radar = s.rig.T_body_radar;
  start.T_body_radar.linear() =
      Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() * s.rig.T_body_radar.linear();
  start.radar_time_offset_s = 0.0;
  const PipelineConfig base =
      apply_calibration(start, run_base_config(ds, "", kDir + "pipeline/online_calibration.yaml"));
  ASSERT_TRUE(base.state.time_offset && base.state.extrinsic && base.state.accel_bias);
  for (const std::string v : {"milli-rio", "milli-rio-doppler", "icp", "doppler-imu"}) {
    const RunResult r = run_dataset(ds, variant_config(v, base));
    ASSERT_TRUE(r.layout.has(StateBlock::kTimeOffset) && r.layout.has(StateBlock::kExtrinsicRotation)) << v;
    const double rot_deg =
        Eigen::AngleAxisd(s.rig.T_body_radar.linear().transpose() * r.final_state.q_body_radar.toRotationMatrix())
            .angle() *
        180.0 / M_PI;
    const double offset_error_s = r.final_state.time_offset_s - s.radar.time_offset_s;
    std::printf("%s: time offset %.2f ms (truth %.1f), extrinsic rotation %.2f deg off\n", v.c_str(),
                1e3 * r.final_state.time_offset_s, 1e3 * s.radar.time_offset_s, rot_deg);
    EXPECT_LT(std::fabs(offset_error_s), 0.002) << v;
    EXPECT_LT(rot_deg, 0.5) << v;
  }
}

TEST(CalibrationScenario, TheDancesCompensationIsWhatPhaseCalibrateMeasuresAt3m) {
  const sim::Scenario raw = sim::load_scenario(kDir + "cal_lab_figure_eight_tilt.yaml");
  const sim::Scenario dance = sim::load_scenario(kDir + "cal_lab_dance.yaml");
  ASSERT_EQ(raw.radar.device_seed, dance.radar.device_seed);
  sim::PhaseCalibrationSetup setup;
  setup.target_distance_m = 3.0;
  setup.placement_sigma_m = 0.003;
  const sim::PhaseCalibrationResult r =
      sim::measure_range_bias_and_phase(read_radar_cfg(raw.radar_config_file), raw.radar, raw.seed, setup);
  const RadarConfig shipped = read_radar_cfg(dance.radar_config_file);
  for (std::size_t k = 0; k < r.comp.coefficients.size(); ++k)
    EXPECT_NEAR(std::abs(shipped.range_phase_comp.coefficients[k] - r.comp.coefficients[k]), 0.0, 1e-9) << k;
  EXPECT_LT(r.residual_rms_deg, 0.5);  // 0.25 deg rms; the 1.5 m reflector placed to 1 cm leaves 1.7
}

}  // namespace
}  // namespace mrio
