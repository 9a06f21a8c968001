#pragma once
/// Offline runs of the pipeline over a whole dataset, and their scores: the code behind `mrio run` and the
/// scenario regression suite (no simulator in here: a dataset is a dataset).

#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/evaluation.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/progress.hpp"

namespace mrio {

/// Association quality against simulation truth (a pair is right when both points are direct returns of
/// the same surface).
struct AssociationQuality {
  bool has_truth = false;
  double precision = 0.0;       ///< right pairs / accepted pairs
  double recall = 0.0;          ///< right pairs / sum over surfaces of min(direct points before, after)
  double ghost_fraction = 0.0;  ///< accepted pairs whose current point is a ghost or noise
  double matches_per_frame = 0.0;
  std::size_t matches = 0;
};

/// A finished run of one variant.
struct RunResult {
  std::string variant;
  PipelineConfig config;
  Trajectory estimate;  ///< T_world_body at each processed scan
  std::vector<PoseEstimate> poses;
  PipelineStats stats;
  HealthReport health;  ///< per-updater counts and NIS, flags
  NavState final_state;  ///< the filter's state after the last scan (biases, time offset, extrinsic)
  StateLayout layout;    ///< which of its blocks were estimated
  AssociationQuality association;
  double latency_p50_ms = 0.0, latency_p99_ms = 0.0, latency_max_ms = 0.0;
  bool evaluated = false;
  EvalResult eval;         ///< against the ground truth, when there is one
  double drift_pct = 0.0;  ///< end-point error after origin alignment / path length [%]
};

/// Feeds every IMU sample and scan of the dataset, in time order, to a fresh pipeline; `progress` hears
/// of every scan fed.
RunResult run_dataset(const Dataset& dataset, const PipelineConfig& config, const EvalConfig& eval = {},
                      const ProgressFn& progress = {});

/// The defaults a dataset implies: its rig, its IMU noise and its Doppler bin (dataset.yaml) on top of `defaults`.
/// A user's
/// --config goes on top of this, and the variant last: variant_config(v, read_pipeline_config(f, dataset_config(ds))).
PipelineConfig dataset_config(const Dataset& dataset, const PipelineConfig& defaults = {});
/// `mrio run`'s configuration before its variant: dataset_config(), then the calibration file (mrio calibrate's
/// calibration.yaml), then the user's config file; an empty name skips that step. Every front end (the CLI, the
/// Python module, the ROS node) resolves its configuration here, so they run the same filter on the same data.
PipelineConfig run_base_config(const Dataset& dataset, const std::string& calibration_file,
                               const std::string& config_file);
/// The configuration of a variant on a dataset with no user config: variant_config(variant, dataset_config(ds)).
PipelineConfig config_for(const Dataset& dataset, const std::string& variant);

/// What `mrio calibrate` writes (calibration.yaml): the radar's mounting and its time offset.
struct Calibration {
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
  double radar_time_offset_s = 0.0;  ///< radar stamp minus IMU time [s]
};
/// Reads calibration.yaml (keys T_body_radar and radar_time_offset_s, both required); errors name file:line.
Calibration read_calibration(const std::string& path);
/// Writes calibration.yaml (what read_calibration reads; 17 significant digits), each of
/// `comments` as a `# ` line before the keys; throws Error naming the file if it cannot be written.
void write_calibration(const std::string& path, const Calibration& calibration,
                       const std::vector<std::string>& comments = {});
/// The filter's final time offset and T_body_radar as a calibration (what `mrio run` writes where they were
/// estimated).
Calibration calibration_of(const NavState& final_state);
/// The rig's T_body_radar and the initial time offset replaced by the calibration's.
PipelineConfig apply_calibration(const Calibration& calibration, const PipelineConfig& base);

/// Reads pipeline parameters from YAML (the sections and keys of estimator/config_schema.hpp, every key
/// optional, unknown keys rejected with file:line) on top of `base`.
PipelineConfig read_pipeline_config(const std::string& path, const PipelineConfig& base = {});
/// The same from YAML text held in memory; `name` stands for the file in messages.
PipelineConfig read_pipeline_config_text(const std::string& text, const std::string& name,
                                         const PipelineConfig& base = {});
/// The resolved configuration as YAML (what read_pipeline_config reads).
std::string pipeline_config_yaml(const PipelineConfig& config);

}  // namespace mrio
