// mrio calibrate: the radar's extrinsic T_body_radar and the radar-IMU time offset, against a reference body
// trajectory (the ground truth): Doppler calibration, or the paper's hand-eye calibration (OpenCV, Horaud)
// on radar-only odometry.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "estimator/runner.hpp"
#include "sim/phase_calibration.hpp"
#include "sim/scenario.hpp"
#include "tools/calibrate/calibrate.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

namespace fs = std::filesystem;

namespace {
/// Roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) [deg], the small-angle friendly decomposition.
Eigen::Vector3d rpy_deg(const Eigen::Matrix3d& R) {
  const double roll = std::atan2(R(2, 1), R(2, 2)), pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
               yaw = std::atan2(R(1, 0), R(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw) * 180.0 / M_PI;
}
}  // namespace

Runner register_calibrate(CLI::App& app) {
  struct Options {
    std::string input, out, method = "doppler", matcher = "icp";
    calib::HandEyeConfig he;
    calib::DopplerCalibConfig dc;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Estimate T_body_radar and the radar-IMU time offset against the ground truth");
  cmd->add_option("INPUT", opt->input, "Dataset folder with ground truth, or a scenario YAML")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--out", opt->out, "Output folder (calibration.yaml, radar_odometry.tum)")->required();
  cmd->add_option("--method", opt->method,
                  "doppler: ego-velocity against the body motion; hand-eye: OpenCV calibrateHandEye (Horaud) on "
                  "radar-only odometry, as the paper")
      ->check(CLI::IsMember({"doppler", "hand-eye"}))
      ->capture_default_str();
  cmd->add_option("--matcher", opt->matcher, "Registration of the radar-only odometry (hand-eye)")
      ->check(CLI::IsMember({"icp", "ndt"}))
      ->capture_default_str();
  cmd->add_option("--window", opt->he.window_s, "Seconds of odometry per hand-eye solve")->capture_default_str();
  cmd->add_option("--max-offset", opt->dc.max_offset_s, "Radar-IMU time offsets searched: +-this [s]")
      ->capture_default_str();
  cmd->add_option("--inlier-threshold", opt->dc.inlier_threshold_mps,
                  "Doppler: RANSAC inlier band of each scan's ego-velocity [m/s] (0: from the Doppler bin)")
      ->capture_default_str();
  return [opt]() {
    Dataset ds;
    if (fs::is_directory(opt->input)) {
      ds = read_dataset(opt->input);
    } else {
      const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      ds = sim::simulate(sim::load_scenario(opt->input), threads).dataset;
    }
    if (!ds.groundtruth) throw Error(opt->input + ": calibration needs a ground-truth body trajectory");
    fs::create_directories(opt->out);
    Eigen::Isometry3d X;
    double offset = 0.0;
    std::string how;
    char buf[512];
    if (opt->method == "doppler") {
      const calib::DopplerCalibResult d = calib::doppler_calibration(ds, *ds.groundtruth, opt->dc);
      X = d.T_body_radar, offset = d.time_offset_s;
      std::snprintf(buf, sizeof buf,
                    "Doppler over %d scans, residual %.3f m/s; 1-sigma rotation [%.2f %.2f %.2f] deg, translation "
                    "[%.1f %.1f %.1f] cm",
                    d.scans, d.residual_rms_mps, d.sigma[0] * 180 / M_PI, d.sigma[1] * 180 / M_PI,
                    d.sigma[2] * 180 / M_PI, 100 * d.sigma[3], 100 * d.sigma[4], 100 * d.sigma[5]);
      how = buf;
    } else {
      MatcherConfig mc;
      mc.type = opt->matcher == "ndt" ? MatcherType::kNdt : MatcherType::kIcp;
      Trajectory radar = calib::radar_odometry(ds, mc);
      write_tum((fs::path(opt->out) / "radar_odometry.tum").string(), radar);
      // The time offset first (angular speed does not depend on the extrinsic), then hand-eye on the
      // odometry moved onto the reference clock.
      const calib::TimeOffsetResult to =
          calib::estimate_time_offset(radar, ds.imu, opt->dc.max_offset_s, opt->dc.offset_step_s);
      offset = to.offset_s;
      const calib::HandEyeResult he = calib::hand_eye(*ds.groundtruth, shifted(radar, -seconds_to_ns(offset)), opt->he);
      X = he.T_body_radar;
      std::snprintf(buf, sizeof buf,
                    "hand-eye (OpenCV Horaud) over %d windows of %.1f s, %d poses; per-window spread %.2f deg, %.1f "
                    "cm; time offset correlation %.3f",
                    he.windows, opt->he.window_s, he.poses, he.rotation_spread_deg, 100 * he.translation_spread_m,
                    to.correlation);
      how = buf;
    }
    const Eigen::Vector3d rpy = rpy_deg(X.linear());
    std::vector<std::string> comments = {"mrio calibrate " + opt->input + ": " + how};
    std::printf(
        "%s\nT_body_radar: translation [%.4f %.4f %.4f] m, roll pitch yaw [%.3f %.3f %.3f] deg\n"
        "radar-IMU time offset: %.2f ms\n",
        how.c_str(), X.translation().x(), X.translation().y(), X.translation().z(), rpy.x(), rpy.y(), rpy.z(),
        1e3 * offset);
    if (ds.info.source == "simulation") {
      // The dataset's rig is the simulated truth.
      const Eigen::Isometry3d& T = ds.info.rig.T_body_radar;
      const Eigen::Matrix3d E = T.linear().transpose() * X.linear();
      const double rot = Eigen::AngleAxisd(E).angle() * 180.0 / M_PI;
      const Eigen::Vector3d dt = X.translation() - T.translation();
      const Eigen::Vector3d e = rpy_deg(E);
      std::snprintf(buf, sizeof buf,
                    "against the simulated truth: rotation %.3f deg (roll %.2f pitch %.2f yaw %.2f), translation "
                    "%.2f cm ([%.1f %.1f %.1f])",
                    rot, e.x(), e.y(), e.z(), 100 * dt.norm(), 100 * dt.x(), 100 * dt.y(), 100 * dt.z());
      std::printf("%s\n", buf);
      comments.push_back(buf);
    }
    write_calibration((fs::path(opt->out) / "calibration.yaml").string(), Calibration{X, offset}, comments);
    std::printf("wrote %s/calibration.yaml\n", opt->out.c_str());
    return 0;
  };
}

Runner register_phase_calibrate(CLI::App& app) {
  struct Options {
    std::string scenario, out;
    std::optional<double> distance, window;
    sim::PhaseCalibrationSetup setup;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "phase-calibrate",
      "Measure a simulated radar's range bias and RX channel phases against a corner reflector (TI's "
      "measureRangeBiasAndRxChanPhase) and write its .cfg with the compRangeBiasAndRxChanPhase line");
  cmd->add_option("SCENARIO", opt->scenario, "Scenario YAML: its .cfg and its radar (radar.device_seed)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "The compensated .cfg to write")->required();
  cmd->add_option("--distance", opt->distance,
                  "Reflector distance on boresight [m] (default: the .cfg's measureRangeBiasAndRxChanPhase)");
  cmd->add_option("--window", opt->window, "Peak search window: +-this [m] (default: the .cfg's)");
  cmd->add_option("--placement-sigma", opt->setup.placement_sigma_m, "Error of the reflector's placement, per axis [m]")
      ->capture_default_str();
  cmd->add_option("--rcs", opt->setup.reflector_rcs_dbsm, "Reflector RCS [dBsm]")->capture_default_str();
  cmd->add_option("--frames", opt->setup.frames, "Frames averaged")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--seed", opt->setup.seed, "Seed of the placement error and the noise")->capture_default_str();
  return [opt]() {
    const sim::Scenario s = sim::load_scenario(opt->scenario);
    const RadarConfig cfg = read_radar_cfg(s.radar_config_file);
    sim::PhaseCalibrationSetup setup = opt->setup;
    setup.target_distance_m = opt->distance.value_or(cfg.measure_range_phase.target_distance_m);
    setup.search_window_m = opt->window.value_or(cfg.measure_range_phase.search_window_m);
    if (!s.radar.device_seed)
      std::fprintf(stderr,
                   "mrio phase-calibrate: warning: %s sets no radar.device_seed; the device measured is the one of "
                   "seed %llu only (mrio run --seed draws another)\n",
                   opt->scenario.c_str(), static_cast<unsigned long long>(s.seed));
    const sim::PhaseCalibrationResult r = sim::measure_range_bias_and_phase(cfg, s.radar, s.seed, setup);
    const std::string line = format_range_phase_comp(r.comp);
    std::ifstream in(s.radar_config_file);
    std::stringstream text;
    text << in.rdbuf();
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%% compRangeBiasAndRxChanPhase measured by mrio phase-calibrate on simulated device %llu: corner "
                  "reflector %.1f dBsm at %.3f m (placed at [%.3f %.3f %.3f] m), %d frames, seed %llu\n"
                  "%% from: mrio phase-calibrate %s\n",
                  static_cast<unsigned long long>(sim::device_seed_of(s.radar, s.seed)), setup.reflector_rcs_dbsm,
                  setup.target_distance_m, r.reflector_radar.x(), r.reflector_radar.y(), r.reflector_radar.z(),
                  setup.frames, static_cast<unsigned long long>(setup.seed), opt->scenario.c_str());
    const std::string out = buf + replace_range_phase_comp(text.str(), line);
    {
      std::ofstream f(opt->out);
      if (!(f << out)) throw Error(opt->out + ": cannot write");
    }
    read_radar_cfg(opt->out);  // what was written must read back
    std::printf(
        "%s\npeak at %.4f m, SNR %.1f dB per antenna; range bias %.4f m\nphase mismatch %.2f deg rms before, %.2f "
        "deg rms after compensation (against the simulated device)\nwrote %s\n",
        line.c_str(), r.peak_range_m, r.peak_snr_db, r.comp.range_bias_m, r.mismatch_rms_deg, r.residual_rms_deg,
        opt->out.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
