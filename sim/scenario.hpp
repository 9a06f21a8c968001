#pragma once
/// Scenarios: a scene, a radar .cfg, a rig, a motion, an IMU model, phenomena switches and a seed, from one
/// YAML file (docs/scenario-format.md); and the simulation that turns one into a dataset.

#include <cstdint>
#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/radar_config.hpp"
#include "estimator/progress.hpp"
#include "sim/baro_sim.hpp"
#include "sim/imu_sim.hpp"
#include "sim/motion.hpp"
#include "sim/radar_sim.hpp"
#include "sim/scene.hpp"
#include "sim/walkers.hpp"

namespace mrio::sim {

/// Accuracy the main estimator variant must reach on a scenario (the regression suite's thresholds).
struct AccuracyThresholds {
  bool present = false;
  double max_ate_trans_rmse_m = 0.0;       ///< [m], origin-aligned
  double max_ate_rot_rmse_deg = 0.0;       ///< [deg]
  double min_association_precision = 0.0;  ///< against simulation truth
};

/// A fully resolved scenario: every default filled in, every path resolved.
struct Scenario {
  std::string file;  ///< the YAML it came from
  std::string name;
  std::string description;
  std::string scene_file;         ///< resolved path of the scene YAML
  std::string radar_config_file;  ///< resolved path of the .cfg
  std::uint64_t seed = 1;
  TimeNs start_time = 1'700'000'000LL * kNsPerSecond;  ///< time of the first sample [ns]
  double duration_s = 0.0;                             ///< 0: the whole motion [s]
  double groundtruth_rate_hz = 200.0;                  ///< [Hz]
  RigExtrinsics rig;
  MotionConfig motion;
  ImuSimConfig imu;
  BaroSimConfig baro;  ///< a barometer where the scenario has a `baro` section
  RadarSimConfig radar;
  WalkerConfig walkers;  ///< people walking through the scene (none by default)
  AccuracyThresholds thresholds;
};

/// Loads a scenario YAML; paths inside are relative to it. Throws Error listing every bad key as
/// "file:line: 'key': what".
Scenario load_scenario(const std::string& path);

/// The resolved scenario as YAML that load_scenario reads back to the same Scenario (paths absolute).
std::string resolved_yaml(const Scenario& scenario);

/// What a simulation produced beyond the dataset: per-frame truth for checks and pictures.
struct SimulationResult {
  Dataset dataset;
  Scene scene;                     ///< the scene simulated (for pictures; loaded once)
  std::vector<RadarFrame> frames;  ///< one per radar scan, same order
  int rays_per_frame = 0;
  double noise_candidates_per_frame = 0.0;  ///< RadarSimulator::noise_candidates_per_frame
  std::vector<std::vector<Eigen::Vector2d>> walker_paths;  ///< per walker, its feet (world x-y) at each radar frame
  double seconds = 0.0;  ///< wall time of the radar simulation [s]
};

/// Runs the scenario: motion, IMU, radar frames (in parallel on `threads` threads; the result does not
/// depend on the thread count), ground truth. seed_override replaces the scenario's seed when non-zero;
/// `progress` hears of every radar frame rendered.
SimulationResult simulate(const Scenario& scenario, int threads = 1, std::uint64_t seed_override = 0,
                          const ProgressFn& progress = {});

}  // namespace mrio::sim
