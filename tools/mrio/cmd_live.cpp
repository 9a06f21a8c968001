// mrio emulate / mrio live: the device emulator on pseudo-terminals, and a live session against real (or
// emulated) hardware: configure the radar, record a dataset, run the estimator and print poses.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/trajectory.hpp"
#include "hardware/live.hpp"
#include "sim/scenario.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}
}  // namespace

Runner register_emulate(CLI::App& app) {
  struct Options {
    std::string scenario;
    double speed = 1.0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("emulate", "Serve an emulated AWR1843 (CLI + data ports) and Xsens IMU on ptys");
  cmd->add_option("SCENARIO", opt->scenario, "Scenario whose simulation the devices stream")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--speed", opt->speed, "Pacing relative to real time")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [opt]() {
    const sim::Scenario s = sim::load_scenario(opt->scenario);
    hw::DeviceEmulator device(sim::simulate(s, 2).dataset, opt->speed);
    std::printf("cli: %s\ndata: %s\nimu: %s\n(streams after sensorStart; Ctrl-C ends)\n", device.cli_path().c_str(),
                device.data_path().c_str(), device.imu_path().c_str());
    std::fflush(stdout);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    while (!g_stop && !device.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (device.finished()) std::printf("stream finished\n");
    return 0;
  };
}

Runner register_live(CLI::App& app) {
  struct Options {
    hw::LiveConfig live;
    std::string cfg, rig;
    std::string variant = "milli-rio";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("live", "Configure the radar, record radar and IMU, print live poses");
  cmd->add_option("--cli", opt->live.cli_port, "Radar CLI port (115200 baud)")->required();
  cmd->add_option("--data", opt->live.data_port, "Radar data port (921600 baud)")->required();
  cmd->add_option("--imu", opt->live.imu_port, "Xsens IMU port (921600 baud); omit for radar only");
  cmd->add_option("--cfg", opt->cfg, "The radar .cfg to upload")->required()->check(CLI::ExistingFile);
  cmd->add_option("--rig", opt->rig, "A dataset.yaml whose rig extrinsics the estimator uses")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->live.out_dir, "Dataset folder to record into")->required();
  cmd->add_option("--duration", opt->live.duration_s, "Stop after this long [s] (0: until Ctrl-C or silence)");
  cmd->add_option("--variant", opt->variant, "Estimator variant")->capture_default_str();
  cmd->add_option("--imu-rate", opt->live.imu_rate_hz,
                  "Configure the Xsens outputs (counter, sample time, acceleration, rate of turn) at this rate "
                  "[Hz]; 0 leaves the device as it is")
      ->capture_default_str();
  cmd->add_option("--imu-baro-rate", opt->live.imu_baro_rate_hz,
                  "Also configure the MTi's barometer (XDI_BaroPressure) at this rate [Hz, at most 50], record it to "
                  "baro.csv and give the estimator its height update; 0: no barometer")
      ->check(CLI::Range(0, 50))
      ->capture_default_str();
  return [opt]() {
    const RadarConfig cfg = read_radar_cfg(opt->cfg);
    PipelineConfig pc = variant_config(opt->variant);
    pc.baro.enabled = opt->live.imu_baro_rate_hz > 0;  // the filter's barometer bias only with a barometer
    if (!opt->rig.empty()) pc.rig = read_dataset_info(opt->rig).rig;
    OdometryPipeline pipe(pc);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    if (opt->live.duration_s <= 0) opt->live.idle_timeout_s = 1e9;  // run until Ctrl-C
    // The poses as they come, in TUM format on the host clock, flushed per pose like the recording.
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> tum(nullptr, &std::fclose);
    const hw::LiveResult r = hw::run_live(
        opt->live, cfg, g_stop,
        [&](const RadarScan& s) {
          if (!tum) {
            const std::string path = opt->live.out_dir + "/estimate.tum";
            tum.reset(std::fopen(path.c_str(), "w"));
            if (!tum) throw Error(path + ": cannot open for writing");
            std::fputs(kTumHeader, tum.get());
          }
          for (const auto& p : pipe.feed_radar(s)) {
            const Eigen::Vector3d t = p.T_world_body.translation();
            std::printf("%s %.3f %.3f %.3f %s\n", format_seconds(p.t).c_str(), t.x(), t.y(), t.z(),
                        p.matched ? "matched" : "predicted");
            std::fputs(tum_row(StampedPose::from_isometry(p.t, p.T_world_body)).c_str(), tum.get());
            std::fflush(tum.get());
          }
          std::fflush(stdout);
        },
        [&](const ImuSample& m) { pipe.feed_imu(m); }, [&](const BaroSample& m) { pipe.feed_baro(m); });
    std::printf("%s: %zu scans, %zu IMU samples, %zu barometer samples recorded in %s (%llu bad radar frames, %llu frame gaps)\n",
                r.stop_reason.c_str(), r.scans, r.imu_samples, r.baro_samples, opt->live.out_dir.c_str(),
                static_cast<unsigned long long>(r.radar.bad_frames),
                static_cast<unsigned long long>(r.radar.frame_gaps));
    if (r.imu_samples > 0) {
      std::printf(
          "radar-IMU alignment (host clock): nearest IMU sample %.2f ms from a scan (median), %.2f ms at "
          "most; IMU arrival = its clock + %.6f s, jitter %.3f ms RMS, %.3f ms typical\n",
          1e3 * r.radar_to_nearest_imu_median_s, 1e3 * r.radar_to_nearest_imu_max_s, r.imu_host_minus_sensor_s,
          1e3 * r.imu_arrival_jitter_s, 1e3 * r.imu_arrival_jitter_robust_s);
    }
    std::printf("poses: %s/estimate.tum\n", opt->live.out_dir.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
