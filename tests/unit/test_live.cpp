// End to end over pseudo-terminals: the emulated AWR1843 and Xsens serve a simulated run; the live
// session configures the radar with the shipped .cfg and records what arrives.
#include <gtest/gtest.h>

#include <algorithm>
#include <condition_variable>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>

#include "estimator/runner.hpp"
#include "hardware/awr_cli.hpp"
#include "hardware/live.hpp"
#include "sim/scenario.hpp"
#include "tests/support/scenario_cache.hpp"

namespace mrio::hw {
namespace {

// Whether this is the ASan + UBSan build (MRIO_SANITIZE): host timing there says little about the code.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif


// A live session on the emulator's ports, recording into the build tree, ending when the devices go quiet.
LiveConfig emulated_session(const DeviceEmulator& device, const std::string& name) {
  LiveConfig c;
  c.cli_port = device.cli_path();
  c.data_port = device.data_path();
  c.imu_port = device.imu_path();
  c.out_dir = std::string(MRIO_BINARY_DIR) + "/" + name;
  c.idle_timeout_s = 0.7;
  return c;
}

TEST(Live, RecordsEveryFrameAndSampleTheEmulatorSent) {
  // GIVEN two seconds of the default scenario served by the emulated devices in real time
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  s.duration_s = 2.0;
  const Dataset sent = sim::simulate(s, 2).dataset;
  DeviceEmulator device(sent, 1.0);
  // WHEN a live session configures the radar and records until the devices go quiet
  const LiveConfig c = emulated_session(device, "test_live");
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

TEST(Live, ConfiguresTheImuAndReportsWhatTheDeviceRefuses) {
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  s.duration_s = 0.5;
  DeviceEmulator device(sim::simulate(s, 2).dataset, 1.0);
  SerialPort imu(device.imu_path(), 921600);
  // A rate the device cannot give: its error reply, named with the step
  try {
    configure_xsens(imu, 100, 500);
    FAIL() << "configured an impossible rate";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SetOutputConfiguration: the device answered error 33"), std::string::npos)
        << e.what();
  }
  // The dataset's rate: acknowledged, and the device now holds the configuration sent
  configure_xsens(imu, 200, 500);
  EXPECT_EQ(device.imu_outputs(), milli_rio_outputs(200));
  // A port where nothing answers: a timeout naming the step
  PtyPair silent = open_pty("silent");
  SerialPort client(silent.slave_path, 921600);
  try {
    configure_xsens(client, 200, 200);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("GoToConfig: no acknowledgement within 200 ms"), std::string::npos)
        << e.what();
  }
}

TEST(Live, RecordsTheImusBarometerWhenAskedFor) {
  // GIVEN a second of the default scenario with a barometer, served by the emulated MTi in its messages
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  s.duration_s = 1.0;
  s.baro.enabled = true;
  const Dataset sent = sim::simulate(s, 2).dataset;
  ASSERT_GT(sent.baro.size(), 40u);
  DeviceEmulator device(sent, 1.0);
  // WHEN a live session asks the MTi for its barometer too
  LiveConfig c = emulated_session(device, "test_live_baro");
  c.imu_baro_rate_hz = 50;
  std::atomic<bool> stop{false};
  std::vector<BaroSample> heard;
  const LiveResult r = run_live(c, read_radar_cfg(s.radar_config_file), stop, {}, {},
                                [&](const BaroSample& b) { heard.push_back(b); });
  // THEN every barometer sample arrives once, in whole pascals, on the time of the IMU sample that carried it,
  // and baro.csv holds what the callback heard
  EXPECT_EQ(device.imu_outputs(), milli_rio_outputs(200, 50));
  ASSERT_EQ(r.baro_samples, sent.baro.size());
  ASSERT_EQ(heard.size(), sent.baro.size());
  const Dataset got = read_dataset(c.out_dir);
  EXPECT_EQ(got.baro, heard);
  for (std::size_t k = 0; k < heard.size(); ++k) EXPECT_EQ(heard[k].pressure_pa, std::round(sent.baro[k].pressure_pa));
  // AND a device without a barometer refuses the request, named with the step
  sim::Scenario plain = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  plain.duration_s = 0.5;
  DeviceEmulator no_baro(sim::simulate(plain, 2).dataset, 1.0);
  SerialPort imu(no_baro.imu_path(), 921600);
  try {
    configure_xsens(imu, 200, 500, 50);
    FAIL() << "a barometer configured on a device without one";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SetOutputConfiguration: the device answered error 33"), std::string::npos)
        << e.what();
  }
}

TEST(Live, EmulatorStopsWhenItsClientStoppedReading) {
  // GIVEN the emulator streaming much faster than real time to a client that started the sensor and then
  // read nothing: the data port's pty queue fills and takes no more bytes
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  s.duration_s = 4.0;
  auto device = std::make_unique<DeviceEmulator>(sim::simulate(s, 2).dataset, 200.0);
  {
    SerialPort cli(device->cli_path(), 115200);
    EXPECT_NE(send_command(cli, "sensorStart", 1000).find("Done"), std::string::npos);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_FALSE(device->finished()) << "the stream should be stalled on the full port, not done";
  // WHEN the emulator is shut down (mrio emulate on SIGTERM)
  std::mutex m;
  std::condition_variable cv;
  bool gone = false;
  std::thread stopper([&] {
    device.reset();
    std::lock_guard<std::mutex> lock(m);
    gone = true;
    cv.notify_one();
  });
  // THEN it ends at once instead of waiting forever in write()
  std::unique_lock<std::mutex> lock(m);
  const bool ended = cv.wait_for(lock, std::chrono::seconds(5), [&] { return gone; });
  if (!ended) {
    ADD_FAILURE() << "the emulator did not stop within 5 s of being told to: blocked writing to a full port";
    std::_Exit(1);  // its thread cannot be joined; end here rather than hang the suite
  }
  lock.unlock();
  stopper.join();
}

TEST(Live, PosesScoreLikeTheOfflineRunOnTheSameScenario) {
  // GIVEN the whole default scenario, served in real time by the emulated devices
  const sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  const Dataset sent = test::cached_simulation(s.file).dataset;  // simulate(s, 2), kept for this build
  // Scans wait up to 250 ms for their IMU (the default 30 ms is a frame at most): on a slow host (a sanitizer
  // build under load) the IMU reader can lag the radar reader by a few frames, and a scan processed before
  // its IMU has arrived is no longer the offline computation.
  PipelineConfig pc = config_for(sent, "milli-rio");
  pc.reorder_window = 250'000'000;
  EvalConfig eval;
  eval.alignment = Alignment::kOrigin;
  const RunResult offline = run_dataset(sent, pc, eval);
  // WHEN a live session runs the same estimator on what arrives (host clock)
  DeviceEmulator device(sent, 1.0);
  const LiveConfig c = emulated_session(device, "test_live_score");
  OdometryPipeline pipe(pc);
  Trajectory live;
  std::atomic<bool> stop{false};
  const LiveResult r = run_live(
      c, read_radar_cfg(s.radar_config_file), stop,
      [&](const RadarScan& scan) {
        for (const auto& p : pipe.feed_radar(scan)) live.push_back(StampedPose::from_isometry(p.t, p.T_world_body));
      },
      [&](const ImuSample& m) { pipe.feed_imu(m); });
  for (const auto& p : pipe.flush()) live.push_back(StampedPose::from_isometry(p.t, p.T_world_body));
  ASSERT_EQ(live.size(), sent.radar.size());
  // THEN, moved onto the sensor clock by the offset the frame numbers give, the live poses score like the
  // offline run of the simulated dataset
  const Dataset got = read_dataset(c.out_dir);
  std::vector<double> offsets;
  for (std::size_t k = 0; k < got.radar.size(); ++k) {
    ASSERT_EQ(got.radar[k].frame, sent.radar[k].frame);
    offsets.push_back(static_cast<double>(sent.radar[k].t - got.radar[k].t));
  }
  const auto offset = static_cast<TimeNs>(median_of(offsets));
  // The live path is the offline path: its poses are exactly those of `mrio run` on the recording, as
  // long as no scan had to be processed before its IMU arrived (a slow host, e.g. a sanitizer build, lets
  // the IMU stream lag by a frame; the pipeline counts those scans and the poses then differ slightly).
  const RunResult rerun = run_dataset(got, pc, eval);
  ASSERT_EQ(rerun.estimate.size(), live.size());
  // Only the scans recorded after the last IMU sample (the session ended between the two streams; under
  // load the IMU reader stops a frame or two early) can have no IMU to cover them.
  const int tail = static_cast<int>(std::count_if(got.radar.begin(), got.radar.end(),
                                                  [&](const RadarScan& scan) { return scan.t > got.imu.back().t; }));
  EXPECT_LE(rerun.stats.scans_ahead_of_imu, std::max(1, tail));
  const double exact = pipe.stats().scans_ahead_of_imu == 0 ? 1e-9 : 0.01;
  for (std::size_t k = 0; k < live.size(); ++k) {
    ASSERT_EQ(live[k].t, rerun.estimate[k].t);
    ASSERT_LT((live[k].p_world - rerun.estimate[k].p_world).norm(), exact)
        << "pose " << k << "; " << pipe.stats().scans_ahead_of_imu << " scans ran ahead of the IMU live";
  }
  const EvalResult online = evaluate(*sent.groundtruth, shifted(live, offset), eval);
  // Every live pose is matched to truth, but on a slow host (a sanitizer build) the arrival jitter can move
  // the first one, or the scans of that disturbed end, just outside the truth's span.
  EXPECT_GE(online.matched + 1 + tail, offline.eval.matched);
  EXPECT_LE(online.matched, offline.eval.matched);
  // The host clock adds about a millisecond of arrival jitter, and the estimator is that sensitive: moving
  // the simulated scans by U(0, 1 ms) alone spreads its offline ATE over 20-28 cm on this scenario (22 cm
  // without; live runs score 16-33 cm, with IMU jitter too). So "scores like" means within that spread.
  EXPECT_LT(online.ate_trans_m.rmse, 0.02 + 2.5 * offline.eval.ate_trans_m.rmse);
  EXPECT_LT(online.ate_rot_deg.rmse, 0.5 + 2.0 * offline.eval.ate_rot_deg.rmse);
  // AND the radar-IMU pairing on the host clock is within half an IMU period (200 Hz) plus jitter
  EXPECT_LT(r.radar_to_nearest_imu_median_s, 3e-3);
  // AND the typical IMU sample arrives within 20 ms of its place: a reader that batched samples (a frame's
  // worth and more) would spread every sample's delay over the batch. The RMS is not bounded: it is the
  // host's scheduling (0.8 ms on an idle 2-core machine, 6 ms with both cores busy, 36 ms once under a
  // sanitizer build beside the CI suite), which a few stalls decide. Under the sanitizers the typical delay
  // itself is the host's (2 ms alone, 21.8 ms once in the parallel unit run): there the bound is a frame
  // period, and batching is caught by the Release suite.
  EXPECT_LT(r.imu_arrival_jitter_robust_s, kSanitized ? 50e-3 : 20e-3);
  std::printf("offline ATE %.2f cm / %.2f deg, live %.2f cm / %.2f deg; scan->IMU %.2f ms, IMU jitter %.3f ms "
              "RMS, %.3f ms typical\n",
              100 * offline.eval.ate_trans_m.rmse, offline.eval.ate_rot_deg.rmse, 100 * online.ate_trans_m.rmse,
              online.ate_rot_deg.rmse, 1e3 * r.radar_to_nearest_imu_median_s, 1e3 * r.imu_arrival_jitter_s,
              1e3 * r.imu_arrival_jitter_robust_s);
}

}  // namespace
}  // namespace mrio::hw
