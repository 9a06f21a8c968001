#pragma once
/// Parameter sweeps: a spec names scenarios, seeds and parameter ranges (grid, random or Latin hypercube)
/// over any pipeline parameter by its config path (e.g. association.max_value_m2). Every cell (one
/// setting x scenario x seed) runs the pipeline on the simulated scenario and yields one CSV row of
/// association quality against simulation truth and trajectory accuracy. The code behind `mrio sweep`.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "estimator/pipeline.hpp"

namespace mrio::sweep {

/// One swept parameter: its config path and the values a grid takes (or the range a sampler draws from).
struct Parameter {
  std::string path;                 ///< "section.key" as in the pipeline config YAML
  std::vector<std::string> values;  ///< explicit values (grid), as YAML scalars
  bool is_range = false;            ///< {min, max[, steps]} given
  double min = 0.0, max = 0.0;
  int steps = 0;  ///< grid points of a range (0: a range is only for random / lhs)
};

enum class Sampling { kGrid, kRandom, kLatinHypercube };

/// Limits on a spec (docs/reliability.md): a list or grid range of one parameter, and the settings a
/// spec expands to (the grid's product or the samples drawn).
constexpr std::size_t kMaxValuesPerParameter = 1000;
constexpr std::size_t kMaxSettings = 1'000'000;

struct Spec {
  std::string file;                    ///< where it was read from
  std::vector<std::string> scenarios;  ///< scenario YAML paths (resolved)
  std::vector<std::uint64_t> seeds;
  std::string variant = "milli-rio";
  Sampling sampling = Sampling::kGrid;
  int samples = 0;  ///< settings drawn by random / lhs
  std::uint64_t sampler_seed = 1;
  std::vector<Parameter> parameters;
  std::string config;  ///< optional base pipeline config YAML (resolved path)
};

/// Reads a spec; every bad key is reported with file and line.
Spec read_spec(const std::string& path);

/// A parameter setting: path -> value (YAML scalar text). Setting 0 is always the default (no override).
using Setting = std::vector<std::pair<std::string, std::string>>;

/// The settings a spec asks for (the default first), deterministic for a spec.
std::vector<Setting> settings(const Spec& spec);

/// One unit of work.
struct Cell {
  std::size_t id = 0;  ///< index in the canonical order (setting-major, then scenario, then seed)
  std::size_t setting = 0;
  std::size_t scenario = 0;
  std::uint64_t seed = 0;
};
std::vector<Cell> cells(const Spec& spec, std::size_t n_settings);

/// What a cell measured.
struct CellResult {
  Cell cell;
  double precision = 0, recall = 0, f1 = 0, ghost_fraction = 0, matches_per_frame = 0;
  double ate_trans_rmse_m = 0, ate_rot_rmse_deg = 0, drift_pct = 0;
  std::size_t frames = 0;
  double runtime_s = 0;
  std::string row;  ///< the CSV row as written (parameters included), without the newline
};

/// The pipeline configuration of a setting on top of `base` (an unknown path is an Error naming it).
PipelineConfig apply_setting(const PipelineConfig& base, const Setting& setting);

/// A fingerprint of everything that decides the cells and their results (not the runtime): rows of
/// another spec are refused on resume and merge.
std::string spec_fingerprint(const Spec& spec, const std::vector<Setting>& settings);

/// Options of a run.
struct RunOptions {
  int jobs = 1;
  int shard_index = 0, shard_count = 1;  ///< run the cells with id % count == index
  bool progress = true;                  ///< a progress bar with ETA on stderr
  /// Folder of the dataset cache (tools/sweep/dataset_cache.hpp) the cells' datasets are read from and
  /// stored in; empty: simulate every (scenario, seed) again.
  std::string cache_dir;
};

/// How a run's datasets were obtained.
struct DatasetCounts {
  std::size_t simulated = 0, from_cache = 0;
};

/// Runs the spec's cells that `out_dir/cells.csv` does not hold yet (resume), appending a row per finished
/// cell (flushed, so a kill loses only the cells in flight). Returns every row of the file afterwards.
std::vector<CellResult> run(const Spec& spec, const std::string& out_dir, const RunOptions& options,
                            DatasetCounts* datasets = nullptr);

/// A cells.csv: its fingerprint, column header and rows.
struct CellsFile {
  std::string fingerprint, columns;
  std::vector<CellResult> rows;
};
/// Reads a cells.csv; a torn last line (a kill mid-write) is ignored, any other bad row is a ParseError.
CellsFile read_cells(const std::string& path);
/// Writes a cells.csv with rows sorted by id.
void write_cells(const std::string& path, const CellsFile& file);

/// Joins shard outputs: one fingerprint required; a cell present twice must agree (runtime aside).
CellsFile merge(const std::vector<std::string>& cell_files);

/// The summary (Markdown): per setting the mean over scenarios and seeds, the best setting by mean ATE
/// and how far it is from the default, and how many cells are missing.
std::string summary(const Spec& spec, const std::vector<Setting>& settings, const std::vector<CellResult>& rows);

/// The value parameter `path` has in setting `index` (the base config's for a parameter it leaves alone).
std::string setting_value(const Spec& spec, const std::vector<Setting>& settings, std::size_t index,
                          const std::string& path);

/// The CSV column names for a spec (cell_id, setting, scenario, seed, parameters, metrics).
std::string columns(const Spec& spec);

}  // namespace mrio::sweep
