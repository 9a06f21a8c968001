#pragma once
/// The figures of a run folder (written by `mrio run`) and of a sweep folder (written by `mrio sweep`):
/// what `mrio plot`, `mrio sweep-plot` and the reports draw.

#include <array>
#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "estimator/runner.hpp"
#include "tools/sweep/sweep.hpp"

namespace mrio::plot {

/// Writes what the run figures need besides the estimate, into `variant_dir`:
/// registered_points.csv (every scan's points put in the world by the estimated pose: x,y,z,snr_db) and
/// association_frame.csv (the frame with the most accepted matches: its previous and current scan in the
/// radar frame with SNR, simulation source kind when known, and the match of each current point).
void write_run_extras(const std::string& variant_dir, const Dataset& dataset, const RunResult& run);

/// Draws RUN_DIR/topview.png (ground truth and every variant's estimate over the registered map points of
/// `main_variant`), errors.png (translational [cm] and rotational [deg] error over time per variant,
/// origin-aligned) and association.png (the main variant's association frame). Variants are the folders
/// of RUN_DIR holding an estimate.tum. Returns the files written. Throws Error when the folder holds no
/// estimate.
std::vector<std::string> write_run_figures(const std::string& run_dir, const std::string& main_variant = "milli-rio");

/// The top view of a simulated run, as `mrio simulate` draws it (BASE.png, .svg, .pdf): the scene's outline
/// (sim::outline_edges), the ground truth, and the points of `frames` (indices into ds.radar) placed by the
/// true pose and coloured by their true source; `walker_paths` (one polyline per walker, world x-y) drawn
/// thin. Returns the files written.
std::vector<std::string> write_simulation_topview(const std::string& base, const std::string& scene_name,
                                                  const std::vector<std::array<Eigen::Vector2d, 2>>& outline,
                                                  const Dataset& dataset, const std::vector<int>& frames,
                                                  const std::vector<std::vector<Eigen::Vector2d>>& walker_paths = {});

/// Heatmap of a metric (a cells.csv column: precision, recall, f1, ghost_fraction, matches_per_frame,
/// ate_trans_rmse_m, ate_rot_rmse_deg, drift_pct, runtime_s) over two swept parameters, each cell the mean
/// over scenarios, seeds and the other parameters.
void write_sweep_heatmap(const std::string& path, const sweep::Spec& spec, const std::vector<sweep::Setting>& sets,
                         const std::vector<sweep::CellResult>& rows, const std::string& x_param,
                         const std::string& y_param, const std::string& metric);

/// Association precision vs ATE, one point per setting (means), its Pareto front drawn and the default
/// marked.
void write_sweep_pareto(const std::string& path, const sweep::Spec& spec, const std::vector<sweep::Setting>& sets,
                        const std::vector<sweep::CellResult>& rows);

/// The default sweep figures: heatmaps of ghost_fraction, matches_per_frame, f1 and ate_trans_rmse_m over
/// the first two parameters (or the only one against itself is skipped), and the Pareto front.
std::vector<std::string> write_sweep_figures(const std::string& dir, const sweep::Spec& spec,
                                             const std::vector<sweep::Setting>& sets,
                                             const std::vector<sweep::CellResult>& rows);

/// A metric of a row by its column name; throws Error naming the known ones.
double metric_of(const sweep::CellResult& row, const std::string& metric);

}  // namespace mrio::plot
