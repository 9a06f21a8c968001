// The boards' virtual arrays, built from TI's own antenna table (mmWave SDK ti/board/antenna_geometry.c), and
// what the IWR6843AOP's array does to the simulated clouds.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <set>

#include "estimator/error.hpp"
#include "sim/antenna_array.hpp"
#include "sim/phase_calibration.hpp"
#include "sim/raycaster.hpp"
#include "tests/support/reflector_shots.hpp"

namespace mrio::sim {
namespace {

const std::string kConfigs = std::string(MRIO_SOURCE_DIR) + "/hardware/configs/";
constexpr double kPi = 3.14159265358979323846;

TEST(AntennaArray, TheBoostFromTisTableIsTheLayoutTheSimulatorHadAlways) {
  // GIVEN the shipped .cfg (chirps TX1, TX3, TX2) and TI's gAntDef_default
  const VirtualArray a =
      virtual_array(ArrayBoard::kAwr1843Boost, read_radar_cfg(kConfigs + "awr1843_milli_rio_20fps.cfg"));
  // THEN the cube's first 8 antennas are the azimuth row at x = 0..7 and the last 4 the raised row at x = 2..5,
  // the layout REFERENCE.md gives and the BOOST path of sim/radar_sim.cpp hard-codes (kAz, kEl)
  for (int n = 0; n < 8; ++n) {
    EXPECT_EQ(a.antennas[n].az, n) << n;
    EXPECT_EQ(a.antennas[n].el, 0) << n;
  }
  for (int n = 0; n < 4; ++n) {
    EXPECT_EQ(a.antennas[8 + n].tx, 2);
    EXPECT_EQ(a.antennas[8 + n].az, 2 + n) << n;
    EXPECT_EQ(a.antennas[8 + n].el, 1) << n;
  }
  for (const auto& v : a.antennas) EXPECT_EQ(v.polarity, 1);
  EXPECT_EQ(a.columns, 8);
  EXPECT_EQ(a.rows, 2);
}

TEST(AntennaArray, TheAopIsTisTxPlusRxOffsetsAGridWithFourHoles) {
  const VirtualArray a =
      virtual_array(ArrayBoard::kIwr6843Aop, read_radar_cfg(kConfigs + "iwr6843aop_handheld_10fps.cfg"));
  // gAntDef_IWR6843AOP: TX (0,0) (2,2) (0,2), RX (1,1) (1,0) (0,1) (0,0) in (azimuth, elevation) half wavelengths;
  // the chirps run TX1, TX2, TX3. A virtual antenna is the sum; rows count the other way from TI's offsets.
  const int tx_az[3] = {0, 2, 0}, tx_el[3] = {0, 2, 2}, rx_az[4] = {1, 1, 0, 0}, rx_el[4] = {1, 0, 1, 0};
  std::set<std::pair<int, int>> cells;
  for (int t = 0; t < 3; ++t) {
    for (int r = 0; r < 4; ++r) {
      const VirtualAntenna& v = a.antennas[static_cast<std::size_t>(4 * t + r)];
      EXPECT_EQ(v.tx, t + 1);
      EXPECT_EQ(v.rx, r + 1);
      EXPECT_EQ(v.az, tx_az[t] + rx_az[r]);
      EXPECT_EQ(v.el, 3 - (tx_el[t] + rx_el[r]));
      EXPECT_EQ(v.polarity, r % 2 ? -1 : 1);  // RX2 and RX4 inverted
      cells.insert({v.az, v.el});
    }
  }
  EXPECT_EQ(cells.size(), 12u);  // no two antennas in one place
  EXPECT_EQ(a.columns, 4);
  EXPECT_EQ(a.rows, 4);
  // The holes: columns 2-3 of the rows TX1 fills (TX2 sits two columns and two rows off TX1 and TX3).
  for (int az = 2; az < 4; ++az)
    for (int el = 2; el < 4; ++el) EXPECT_EQ(cells.count({az, el}), 0u) << az << "," << el;
}

TEST(AntennaArray, AConfigTheArrayCannotRunIsAnErrorNamingIt) {
  RadarConfig cfg = read_radar_cfg(kConfigs + "iwr6843aop_handheld_10fps.cfg");
  cfg.chirps[1].tx_mask = 0b101;  // two TX in one chirp (BPM or beamforming): not the TDM-MIMO cube
  try {
    virtual_array(ArrayBoard::kIwr6843Aop, cfg);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(
        std::string(e.what()).find("iwr6843aop_handheld_10fps.cfg: the TI IWR6843AOP array needs one TX per chirp"),
        std::string::npos)
        << e.what();
  }
  cfg = read_radar_cfg(kConfigs + "iwr6843aop_handheld_10fps.cfg");
  cfg.chirps[2].tx_mask = 0b001;  // TX1 twice
  EXPECT_THROW(virtual_array(ArrayBoard::kIwr6843Aop, cfg), Error);
  EXPECT_THROW(board_from_name("iwr1443boost"), Error);
  EXPECT_EQ(board_from_name(board_name(ArrayBoard::kIwr6843Aop)), ArrayBoard::kIwr6843Aop);
}

RadarSimConfig clean_aop() {
  RadarSimConfig r;
  r.array = ArrayBoard::kIwr6843Aop;
  r.array_phase_error_deg = 0.0;
  r.fov_az_deg = r.fov_el_deg = 140.0;
  r.beamwidth_az_deg = r.beamwidth_el_deg = 110.0;
  r.phenomena.false_alarms = false;
  r.phenomena.fluctuation = false;
  return r;
}

/// Where the strongest detection near a reflector's range points, over 8 frames: its mean elevation and mean
/// direction error [deg].
struct Seen {
  double elevation_deg = 0.0, direction_error_deg = 0.0;
  int frames = 0;
};
Seen look_at(const RadarConfig& cfg, const RadarSimConfig& radar, const Eigen::Vector3f& p) {
  Seen s;
  for (const Eigen::Vector3d& u : test::reflector_shots(cfg, radar, p, 8)) {
    s.elevation_deg += std::asin(u.z()) * 180 / kPi;
    s.direction_error_deg += std::acos(std::clamp(u.dot(p.cast<double>().normalized()), -1.0, 1.0)) * 180 / kPi;
    ++s.frames;
  }
  if (s.frames) s.elevation_deg /= s.frames, s.direction_error_deg /= s.frames;
  return s;
}

Eigen::Vector3f at(double range, double az_deg, double el_deg) {
  const double a = az_deg * kPi / 180, e = el_deg * kPi / 180;
  return static_cast<float>(range) * Eigen::Vector3f(static_cast<float>(std::cos(e) * std::cos(a)),
                                                     static_cast<float>(std::cos(e) * std::sin(a)),
                                                     static_cast<float>(std::sin(e)));
}

TEST(AopArray, SeesElevationAcrossItsWideViewAsTheAngleFftsQuantiseIt) {
  // GIVEN a reflector at 4 m, at elevations from -50 to +50 deg and azimuths either side
  const RadarConfig cfg = read_radar_cfg(kConfigs + "iwr6843aop_handheld_10fps.cfg");
  for (double el : {-50.0, -25.0, 0.0, 25.0, 50.0}) {
    for (double az : {-35.0, 20.0}) {
      const Seen s = look_at(cfg, clean_aop(), at(4.0, az, el));
      ASSERT_GT(s.frames, 6) << el << " " << az;
      // THEN its elevation comes back to within the 64-point elevation FFT's step (2/64 in sin: 1.8 deg at
      // boresight, 2.8 at 50 deg) and its direction within that of both FFTs
      EXPECT_NEAR(s.elevation_deg, el, 3.0) << "az " << az;
      EXPECT_LT(s.direction_error_deg, 4.5) << "el " << el << " az " << az;
    }
  }
}

TEST(AopArray, WithoutTheConfigsInvertedRxCompensationItsAnglesGoWrongAsOnTheChip) {
  // GIVEN the AOP .cfg, and the same .cfg with the BOOST's all-ones compensation instead of +1 -1 +1 -1
  const RadarConfig aop = read_radar_cfg(kConfigs + "iwr6843aop_handheld_10fps.cfg");
  RadarConfig ones = aop;
  for (auto& c : ones.range_phase_comp.coefficients) c = 1.0;
  const Eigen::Vector3f p = at(4.0, 10.0, 5.0);
  const Seen right = look_at(aop, clean_aop(), p), wrong = look_at(ones, clean_aop(), p);
  // THEN with the right coefficients the reflector is where it is, with the wrong ones its azimuth flips off
  // by tens of degrees (the inverted RX turn a boresight return into an end-fire one)
  ASSERT_GT(right.frames, 6);
  EXPECT_LT(right.direction_error_deg, 3.0);
  EXPECT_TRUE(wrong.frames == 0 || wrong.direction_error_deg > 20.0) << wrong.direction_error_deg;
}

TEST(AopArray, ThePhaseCalibrationFindsTheInvertedRx) {
  // GIVEN an AOP whose only mismatch is its board's inverted RX2 and RX4 (no random phase error)
  const RadarConfig cfg = read_radar_cfg(kConfigs + "iwr6843aop_handheld_10fps.cfg");
  PhaseCalibrationSetup setup;
  setup.placement_sigma_m = 0.0;
  const PhaseCalibrationResult r = measure_range_bias_and_phase(cfg, clean_aop(), 1, setup);
  // THEN the chip's own measurement writes the compensation TI's Visualizer ships for the AOP: +1 -1 +1 -1 per TX
  const std::complex<double> ref = r.comp.coefficients[0];
  for (std::size_t n = 0; n < 12; ++n) {
    const std::complex<double> rel = r.comp.coefficients[n] / ref;
    EXPECT_NEAR(rel.real(), n % 2 ? -1.0 : 1.0, 0.02) << n;
    EXPECT_NEAR(rel.imag(), 0.0, 0.02) << n;
  }
}

}  // namespace
}  // namespace mrio::sim
