// End to end over pseudo-terminals: the emulated AWR1843 and Xsens serve a simulated run; the live
// session configures the radar with the shipped .cfg and records what arrives.
#include <gtest/gtest.h>

#include "hardware/live.hpp"
#include "sim/scenario.hpp"

namespace mrio::hw {
namespace {

TEST(Live, RecordsEveryFrameAndSampleTheEmulatorSent) {
  // GIVEN two seconds of the default scenario served by the emulated devices in real time
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  s.duration_s = 2.0;
  const Dataset sent = sim::simulate(s, 2).dataset;
  DeviceEmulator device(sent, 1.0);
  // WHEN a live session configures the radar and records until the devices go quiet
  LiveConfig c;
  c.cli_port = device.cli_path();
  c.data_port = device.data_path();
  c.imu_port = device.imu_path();
  c.out_dir = std::string(MRIO_BINARY_DIR) + "/test_live";
  c.idle_timeout_s = 0.7;
  std::atomic<bool> stop{false};
  const RadarConfig cfg = read_radar_cfg(s.radar_config_file);
  const LiveResult r = run_live(c, cfg, stop);
  EXPECT_EQ(r.stop_reason, "device quiet");
  // THEN the recorded dataset holds every frame and every point (float precision) and every IMU sample
  const Dataset got = read_dataset(c.out_dir);
  ASSERT_EQ(got.radar.size(), sent.radar.size());
  for (std::size_t k = 0; k < got.radar.size(); ++k) {
    ASSERT_EQ(got.radar[k].frame, sent.radar[k].frame);
    ASSERT_EQ(got.radar[k].detections.size(), sent.radar[k].detections.size()) << "frame " << k;
    for (std::size_t i = 0; i < got.radar[k].detections.size(); ++i) {
      const auto& a = got.radar[k].detections[i];
      const auto& b = sent.radar[k].detections[i];
      EXPECT_LT((a.p_radar - b.p_radar).norm(), 1e-5 * (1.0 + b.p_radar.norm()));
      EXPECT_NEAR(a.doppler_mps, b.doppler_mps, 1e-6);
      EXPECT_NEAR(a.snr_db, b.snr_db, 0.051);  // side info carries 0.1 dB steps
    }
  }
  ASSERT_EQ(got.imu.size(), sent.imu.size());
  for (std::size_t i = 0; i < got.imu.size(); ++i) {
    EXPECT_LT((got.imu[i].accel - sent.imu[i].accel).norm(), 1e-5);
    EXPECT_LT((got.imu[i].gyro - sent.imu[i].gyro).norm(), 1e-6);
  }
  // AND host timestamps are paced like the sensor: frame intervals near the 50 ms period
  const double span = ns_to_seconds(got.radar.back().t - got.radar.front().t);
  EXPECT_NEAR(span, ns_to_seconds(sent.radar.back().t - sent.radar.front().t), 0.1);
  EXPECT_EQ(got.info.source, "live");
}

}  // namespace
}  // namespace mrio::hw
