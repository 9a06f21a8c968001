#include <gtest/gtest.h>

#include <complex>
#include <sstream>

#include "estimator/error.hpp"
#include "estimator/radar_config.hpp"

namespace mrio {
namespace {

const std::string kConfigs = std::string(MRIO_SOURCE_DIR) + "/hardware/configs/";

TEST(RadarConfig, PaperConfigDerivesThePaperFigures) {
  const RadarConfig cfg = read_radar_cfg(kConfigs + "awr1843_milli_rio_20fps.cfg");
  const RadarDerived d = derive(cfg);
  // Hand-computed from TI's formulas: S = 70 MHz/us, fs = 10.5 Msps, Ns = 512, Tc = 144 us, f0 = 76 GHz.
  EXPECT_NEAR(d.range_resolution_m, 299792458.0 * 10.5e6 / (2 * 70e12 * 512), 1e-12);
  EXPECT_NEAR(d.range_resolution_m, 0.043, 0.001);              // paper: 4.3 cm
  EXPECT_NEAR(d.max_range_m, 22.484, 0.001);                    // paper: 22.55 m
  EXPECT_NEAR(d.max_radial_velocity_mps, 2.2828, 1e-4);         // paper: 2.28 m/s
  EXPECT_NEAR(d.radial_velocity_resolution_mps, 0.2853, 1e-4);  // paper: 0.29 m/s
  EXPECT_DOUBLE_EQ(d.frame_rate_hz, 20.0);
  EXPECT_EQ(d.num_tx, 3);
  EXPECT_EQ(d.num_rx, 4);
  EXPECT_EQ(d.num_virtual_antennas, 12);
  EXPECT_EQ(d.num_azimuth_antennas, 8);
  EXPECT_TRUE(d.has_elevation);
  EXPECT_NEAR(d.azimuth_resolution_deg, 14.32, 0.01);
  EXPECT_DOUBLE_EQ(d.cfar_threshold_db, 15.0);
  EXPECT_EQ(d.num_range_bins, 512);
  EXPECT_EQ(d.num_doppler_bins, 16);
  EXPECT_NEAR(d.active_frame_time_s, 3 * 16 * 144e-6, 1e-12);
  EXPECT_LT(d.active_frame_time_s, 1.0 / d.frame_rate_hz);
  EXPECT_EQ(cfg.aoa_az_min_deg, -60.0);
  EXPECT_EQ(cfg.cfar_range_max_m, 20.0);
  EXPECT_EQ(cfg.commands.front().text, "sensorStop");
  EXPECT_EQ(cfg.commands.back().text, "sensorStart");
}

TEST(RadarConfig, TiDefaultDerivesItsFigures) {
  const RadarDerived d = derive(read_radar_cfg(kConfigs + "awr1843_ti_default_3d.cfg"));
  EXPECT_NEAR(d.range_resolution_m, 0.04357, 1e-5);
  EXPECT_NEAR(d.max_range_m, 11.154, 1e-3);
  EXPECT_NEAR(d.max_radial_velocity_mps, 1.0010, 1e-4);
  EXPECT_NEAR(d.radial_velocity_resolution_mps, 0.1251, 1e-4);
  EXPECT_DOUBLE_EQ(d.frame_rate_hz, 10.0);
}

TEST(RadarConfig, CalibrationConfigTradesRangeForDopplerResolution) {
  // Four times the Doppler resolution of the 20 fps configuration, half its range resolution, the same
  // maximum range and radial velocity (the figures in its header).
  const RadarDerived fine = derive(read_radar_cfg(kConfigs + "awr1843_calibration_fine_doppler.cfg"));
  const RadarDerived base = derive(read_radar_cfg(kConfigs + "awr1843_milli_rio_20fps.cfg"));
  EXPECT_NEAR(fine.range_resolution_m, 0.0878, 1e-4);
  EXPECT_NEAR(fine.radial_velocity_resolution_mps, 0.0713, 1e-4);
  EXPECT_NEAR(fine.radial_velocity_resolution_mps * 4.0, base.radial_velocity_resolution_mps, 1e-9);
  EXPECT_NEAR(fine.max_range_m, base.max_range_m, 1e-9);
  EXPECT_NEAR(fine.max_radial_velocity_mps, base.max_radial_velocity_mps, 1e-9);
  EXPECT_DOUBLE_EQ(fine.frame_rate_hz, 20.0);
}

TEST(RadarConfig, AopHandheldConfigQuantisesAsTheRealBag) {
  // The figures its header gives, which `mrio stats` measures on the real bag: range steps of 0.0782 m and
  // Doppler steps of 0.1249 m/s (docs/simulator.md), in the 60-64 GHz band.
  const RadarConfig cfg = read_radar_cfg(kConfigs + "iwr6843aop_handheld_10fps.cfg");
  const RadarDerived d = derive(cfg);
  EXPECT_NEAR(d.range_resolution_m, 299792458.0 * 5e6 / (2 * 37.5e12 * 256), 1e-12);
  EXPECT_NEAR(d.range_resolution_m, 0.0782, 0.0005);
  EXPECT_NEAR(d.radial_velocity_resolution_mps, 0.1249, 0.0005);
  EXPECT_NEAR(d.max_radial_velocity_mps, 4.0, 0.01);
  EXPECT_NEAR(d.max_range_m, 20.0, 0.05);
  EXPECT_NEAR(d.wavelength_m, 299792458.0 / 60.75e9, 1e-12);
  EXPECT_DOUBLE_EQ(d.frame_rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(d.cfar_threshold_db, 6.0);
  EXPECT_EQ(d.num_virtual_antennas, 12);
  EXPECT_EQ(d.num_doppler_bins, 64);
  // RX2 and RX4 inverted, as TI's Visualizer writes the compensation for the AOP.
  for (std::size_t n = 0; n < 12; ++n)
    EXPECT_EQ(cfg.range_phase_comp.coefficients[n], std::complex<double>(n % 2 ? -1.0 : 1.0, 0.0)) << n;
  // Peak grouping on the Doppler pass alone: the bag reports one return in two adjacent range bins.
  EXPECT_FALSE(cfg.cfar_range.peak_grouping);
  EXPECT_TRUE(cfg.cfar_doppler.peak_grouping);
}

TEST(RadarConfig, SummaryForDatasets) {
  const RadarSummary s = summarize(read_radar_cfg(kConfigs + "awr1843_milli_rio_20fps.cfg"));
  EXPECT_EQ(s.config, "awr1843_milli_rio_20fps.cfg");
  EXPECT_EQ(s.model, "AWR1843");
  EXPECT_DOUBLE_EQ(s.azimuth_fov_deg, 120.0);
  EXPECT_DOUBLE_EQ(s.max_range_m, 20.0);  // cfarFovCfg caps it below 0.9 * 22.48 m
}

TEST(RadarConfig, TwoTxAzimuthOnlyHasNoElevation) {
  std::stringstream ss(
      "channelCfg 15 5 0\nprofileCfg 0 77 100 6 60 0 0 60 1 256 6000 0 0 30\n"
      "chirpCfg 0 0 0 0 0 0 0 1\nchirpCfg 1 1 0 0 0 0 0 4\nframeCfg 0 1 32 0 100 1 0\n");
  const RadarDerived d = derive(read_radar_cfg(ss, "2tx.cfg"));
  EXPECT_FALSE(d.has_elevation);
  EXPECT_EQ(d.num_azimuth_antennas, 8);
  EXPECT_EQ(d.chirps_per_loop, 2);
}

struct BadCfg {
  const char* name;
  const char* text;
  const char* expected;
};

class RadarConfigErrors : public ::testing::TestWithParam<BadCfg> {};

TEST_P(RadarConfigErrors, NameFileLineAndProblem) {
  std::stringstream ss(GetParam().text);
  try {
    read_radar_cfg(ss, "bad.cfg");
    FAIL() << "accepted: " << GetParam().text;
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().expected), std::string::npos) << e.what();
  }
}

#define GOOD_PROFILE "profileCfg 0 77 100 6 60 0 0 60 1 256 6000 0 0 30\n"
#define GOOD_TAIL "chirpCfg 0 0 0 0 0 0 0 1\nframeCfg 0 0 16 0 100 1 0\n"

INSTANTIATE_TEST_SUITE_P(
    Cases, RadarConfigErrors,
    ::testing::Values(
        BadCfg{"unknown", "% c\nchannelCfg 15 7 0\nfoo 1 2\n", "bad.cfg:3: unknown command 'foo'"},
        BadCfg{"arg_count", "channelCfg 15 7\n", "bad.cfg:1: channelCfg: expected 3 arguments"},
        BadCfg{"not_number", "channelCfg 15 x 0\n", "bad.cfg:1: column 'txChannelEn': 'x' is not a number"},
        BadCfg{"band", "channelCfg 15 7 0\nprofileCfg 0 82 100 6 60 0 0 60 1 256 6000 0 0 30\n",
               "bad.cfg:2: profileCfg: start frequency 82 GHz outside the 76-81 GHz (xWR18xx) and 60-64 GHz"},
        BadCfg{"band_between", "channelCfg 15 7 0\nprofileCfg 0 70 100 6 60 0 0 60 1 256 6000 0 0 30\n",
               "bad.cfg:2: profileCfg: start frequency 70 GHz outside"},
        BadCfg{"ramp_high_60", "channelCfg 15 7 0\nprofileCfg 0 62 100 6 60 0 0 60 1 256 6000 0 0 30\n",
               "bad.cfg:2: profileCfg: ramp ends at 65.6 GHz, above 64 GHz"},
        BadCfg{"ramp_short", "channelCfg 15 7 0\nprofileCfg 0 77 100 6 40 0 0 60 1 256 6000 0 0 30\n",
               "bad.cfg:2: profileCfg: sampling ends at"},
        BadCfg{"ramp_high", "channelCfg 15 7 0\nprofileCfg 0 79 100 6 60 0 0 60 1 256 6000 0 0 30\n",
               "bad.cfg:2: profileCfg: ramp ends at 82.6 GHz"},
        BadCfg{"two_profiles", "channelCfg 15 7 0\n" GOOD_PROFILE GOOD_PROFILE, "bad.cfg:3: profileCfg: more than one"},
        BadCfg{"tx_not_enabled",
               "channelCfg 15 1 0\n" GOOD_PROFILE "chirpCfg 0 0 0 0 0 0 0 4\nframeCfg 0 0 16 0 100 1 0\n",
               "bad.cfg:3: chirpCfg: TX mask 4 uses antennas"},
        BadCfg{"chirp_missing",
               "channelCfg 15 7 0\n" GOOD_PROFILE "chirpCfg 0 0 0 0 0 0 0 1\nframeCfg 0 2 16 0 100 1 0\n",
               "bad.cfg:4: frameCfg: chirp 1 has no chirpCfg"},
        BadCfg{"missing_frame", "channelCfg 15 7 0\n" GOOD_PROFILE "chirpCfg 0 0 0 0 0 0 0 1\n",
               "bad.cfg: missing required command 'frameCfg'"},
        BadCfg{"subframe", "channelCfg 15 7 0\ncfarCfg 1 0 2 8 4 3 0 15 1\n", "bad.cfg:2: cfarCfg: subframe 1"},
        BadCfg{"adv_frame", "advFrameCfg 1 0 0 1 0\n", "bad.cfg:1: advFrameCfg: advanced"},
        BadCfg{"cfar_dir", "cfarCfg -1 2 2 8 4 3 0 15 1\n", "bad.cfg:1: cfarCfg: procDirection must be"},
        BadCfg{"fov", "aoaFovCfg -1 60 -60 -20 20\n", "bad.cfg:1: aoaFovCfg: need"},
        BadCfg{"loops", "frameCfg 0 0 0 0 100 1 0\n", "bad.cfg:1: frameCfg: numLoops must be in 1..255"},
        // Found by fuzzing: a double beyond int's range (undefined behaviour when converted), and a chirp range
        // that would have built one map entry per chirp.
        BadCfg{"int_range", "frameCfg 0 0 1.4e45 0 100 1 0\n", "bad.cfg:1: frameCfg: numLoops 1.4e+45 is out of range"},
        BadCfg{"chirp_range", "channelCfg 15 7 0\n" GOOD_PROFILE "chirpCfg 0 100000000 0 0 0 0 0 1\n",
               "bad.cfg:3: chirpCfg: endIdx 100000000 beyond the chip's 512 chirp configurations"},
        BadCfg{"frame_chirp_range", "frameCfg 0 600 16 0 100 1 0\n",
               "bad.cfg:1: frameCfg: chirp indices must be in 0..511"},
        BadCfg{"nan", "frameCfg 0 0 16 0 nan 1 0\n", "bad.cfg:1: column 'framePeriodicity': non-finite value"},
        BadCfg{"comp_count", "compRangeBiasAndRxChanPhase 0.0 1 0 1 0\n",
               "bad.cfg:1: compRangeBiasAndRxChanPhase: expected 25 arguments"},
        BadCfg{"comp_q15", "compRangeBiasAndRxChanPhase 0.0 1 0 1 0 1 0 1.5 0 1 0 1 0 1 0 1 0 1 0 1 0 1 0 1 0\n",
               "bad.cfg:1: compRangeBiasAndRxChanPhase: coefficient of virtual antenna 3 outside -1..1"},
        BadCfg{"comp_zero", "compRangeBiasAndRxChanPhase 0.0 1 0 1 0 1 0 1 0 1 0 1 0 1 0 1 0 0 0 1 0 1 0 1 0\n",
               "bad.cfg:1: compRangeBiasAndRxChanPhase: coefficient of virtual antenna 8 is zero"},
        BadCfg{"measure_distance", "measureRangeBiasAndRxChanPhase 1 -1.5 0.2\n",
               "bad.cfg:1: measureRangeBiasAndRxChanPhase: targetDistance and searchWin must be positive"}),
    [](const ::testing::TestParamInfo<BadCfg>& p) { return std::string(p.param.name); });

TEST(RadarConfig, PhaseCompensationWritesAndReadsBack) {
  // The shipped configurations carry unity coefficients and TI's measurement setup.
  const RadarConfig plain =
      read_radar_cfg(std::string(MRIO_SOURCE_DIR) + "/hardware/configs/awr1843_milli_rio_20fps.cfg");
  for (const auto& c : plain.range_phase_comp.coefficients) EXPECT_EQ(c, std::complex<double>(1.0, 0.0));
  EXPECT_FALSE(plain.measure_range_phase.enabled);
  EXPECT_DOUBLE_EQ(plain.measure_range_phase.target_distance_m, 1.5);
  EXPECT_DOUBLE_EQ(plain.measure_range_phase.search_window_m, 0.2);

  RangePhaseCompCfg comp;
  comp.range_bias_m = -0.0123;
  for (int k = 0; k < kCompVirtualAntennas; ++k)
    comp.coefficients[static_cast<std::size_t>(k)] = std::polar(0.9 + 0.01 * k, 0.3 * k - 1.5);
  const std::string text =
      "% a comment\nchannelCfg 15 1 0\n" GOOD_PROFILE
      "compRangeBiasAndRxChanPhase 0.0 1 0 1 0 1 0 1 0 1 0 1 0 1 0 1 0 1 0 1 0 1 0 1 0\n" GOOD_TAIL "sensorStart\n";
  const std::string replaced = replace_range_phase_comp(text, format_range_phase_comp(comp));
  std::stringstream ss(replaced);
  const RadarConfig cfg = read_radar_cfg(ss, "replaced.cfg");
  EXPECT_NEAR(cfg.range_phase_comp.range_bias_m, comp.range_bias_m, 1e-9);
  for (std::size_t k = 0; k < comp.coefficients.size(); ++k)
    EXPECT_NEAR(std::abs(cfg.range_phase_comp.coefficients[k] - comp.coefficients[k]), 0.0, 1e-5) << k;
  // Every other line stays, in place: the comment, and the same commands in the same order.
  std::stringstream orig(text);
  const RadarConfig before = read_radar_cfg(orig, "orig.cfg");
  ASSERT_EQ(cfg.commands.size(), before.commands.size());
  for (std::size_t i = 0; i < cfg.commands.size(); ++i)
    EXPECT_EQ(cfg.commands[i].text.substr(0, 12), before.commands[i].text.substr(0, 12));
  EXPECT_EQ(replaced.rfind("% a comment\n", 0), 0u);
  // Without a compensation line, it goes in before sensorStart (the chip reads it before it starts).
  const std::string no_comp = "channelCfg 15 1 0\n" GOOD_PROFILE GOOD_TAIL "sensorStart\n";
  const std::string added = replace_range_phase_comp(no_comp, format_range_phase_comp(comp));
  EXPECT_LT(added.find("compRangeBiasAndRxChanPhase"), added.find("sensorStart"));
}

TEST(RadarConfig, AcceptsTrailingCommentsAndCrLf) {
  std::stringstream ss("channelCfg 15 1 0 % one TX\r\n" GOOD_PROFILE GOOD_TAIL "sensorStart\r\n");
  const RadarConfig cfg = read_radar_cfg(ss, "ok.cfg");
  EXPECT_EQ(cfg.commands[0].text, "channelCfg 15 1 0");
  EXPECT_EQ(cfg.commands[0].line, 1);
}

}  // namespace
}  // namespace mrio
