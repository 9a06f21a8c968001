// mrio sweep / mrio sweep-merge: association (and any pipeline) parameter sweeps over scenarios and seeds.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "estimator/error.hpp"
#include "tools/mrio/commands.hpp"
#include "tools/plot/figures.hpp"
#include "tools/sweep/sweep.hpp"

namespace mrio::cli {

namespace fs = std::filesystem;

namespace {
/// summary.md, the default figures and report.md (the summary with the figures).
void write_outputs(const std::string& dir, const sweep::Spec& spec, const std::vector<sweep::Setting>& sets,
                   const std::vector<sweep::CellResult>& rows, bool figures) {
  const std::string text = sweep::summary(spec, sets, rows);
  std::ofstream((fs::path(dir) / "summary.md").string()) << text;
  std::fputs(text.c_str(), stdout);
  std::string report = text + "\n";
  if (figures) {
    for (const auto& f : plot::write_sweep_figures(dir, spec, sets, rows)) {
      const std::string name = fs::path(f).filename().string();
      report += "![" + name + "](" + name + ")\n\n";
    }
  }
  report += "Rows: `cells.csv` (one per cell). Other heatmaps: `mrio sweep-plot " + dir + " --spec " + spec.file +
            " --x PARAM --y PARAM --metric NAME`.\n";
  std::ofstream((fs::path(dir) / "report.md").string()) << report;
}
}  // namespace

Runner register_sweep(CLI::App& app) {
  struct Options {
    std::string spec, out, shard = "1/1";
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    bool quiet = false, no_figures = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sweep", "Sweep pipeline parameters over scenarios and seeds (resumable)");
  cmd->add_option("SPEC", opt->spec, "Sweep spec YAML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output folder (cells.csv, summary.md); rerun to resume")->required();
  cmd->add_option("--jobs", opt->jobs, "Cells run in parallel")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--shard", opt->shard, "Run only slice K of N (K/N), e.g. one task of a job array")
      ->capture_default_str();
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
  cmd->add_flag("--no-figures", opt->no_figures, "Skip the PNG figures");
  return [opt]() {
    int k = 0, n = 0;
    char tail = 0;
    if (std::sscanf(opt->shard.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 1 || k > n)
      throw Error("--shard '" + opt->shard + "': expected K/N with 1 <= K <= N");
    const sweep::Spec spec = sweep::read_spec(opt->spec);
    sweep::RunOptions ro;
    ro.jobs = opt->jobs;
    ro.shard_index = k - 1;
    ro.shard_count = n;
    ro.progress = !opt->quiet;
    const auto rows = sweep::run(spec, opt->out, ro);
    write_outputs(opt->out, spec, sweep::settings(spec), rows, !opt->no_figures);
    std::printf("wrote %s/cells.csv (%zu cells), summary.md, report.md\n", opt->out.c_str(), rows.size());
    return 0;
  };
}

Runner register_sweep_merge(CLI::App& app) {
  struct Options {
    std::vector<std::string> inputs;
    std::string spec, out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sweep-merge", "Join the shards of a sweep into one cells.csv and summary");
  cmd->add_option("SHARDS", opt->inputs, "Shard output folders (or their cells.csv)")->required();
  cmd->add_option("--spec", opt->spec, "The sweep spec the shards ran")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output folder")->required();
  return [opt]() {
    const sweep::Spec spec = sweep::read_spec(opt->spec);
    const auto sets = sweep::settings(spec);
    std::vector<std::string> files;
    for (const auto& in : opt->inputs)
      files.push_back(fs::is_directory(in) ? (fs::path(in) / "cells.csv").string() : in);
    sweep::CellsFile merged = sweep::merge(files);
    const std::string fp = sweep::spec_fingerprint(spec, sets);
    if (merged.fingerprint != fp)
      throw Error(files.front() + ": written by another spec than " + opt->spec + " (fingerprint " +
                  merged.fingerprint + ", the spec's " + fp + ")");
    fs::create_directories(opt->out);
    sweep::write_cells((fs::path(opt->out) / "cells.csv").string(), merged);
    write_outputs(opt->out, spec, sets, merged.rows, true);
    const std::size_t total = sweep::cells(spec, sets.size()).size();
    std::printf("merged %zu files: %zu of %zu cells into %s/cells.csv\n", files.size(), merged.rows.size(), total,
                opt->out.c_str());
    return 0;
  };
}

Runner register_sweep_plot(CLI::App& app) {
  struct Options {
    std::string dir, spec, x, y, out;
    std::vector<std::string> metrics = {"ate_trans_rmse_m"};
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sweep-plot", "Heatmaps of sweep metrics over any two swept parameters");
  cmd->add_option("DIR", opt->dir, "Sweep output folder (holds cells.csv)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--spec", opt->spec, "The sweep spec")->required()->check(CLI::ExistingFile);
  cmd->add_option("--x", opt->x, "Parameter along x (config path)")->required();
  cmd->add_option("--y", opt->y, "Parameter along y (config path)")->required();
  cmd->add_option("--metric", opt->metrics, "Metrics (cells.csv columns)")->capture_default_str();
  return [opt]() {
    const sweep::Spec spec = sweep::read_spec(opt->spec);
    const auto sets = sweep::settings(spec);
    const auto cells = sweep::read_cells((fs::path(opt->dir) / "cells.csv").string());
    if (cells.fingerprint != sweep::spec_fingerprint(spec, sets))
      throw Error(opt->dir + "/cells.csv: written by another spec than " + opt->spec);
    for (const auto& m : opt->metrics) {
      const std::string path = (fs::path(opt->dir) / ("heatmap_" + m + "_" + opt->x + "_" + opt->y + ".png")).string();
      plot::write_sweep_heatmap(path, spec, sets, cells.rows, opt->x, opt->y, m);
      std::printf("wrote %s\n", path.c_str());
    }
    return 0;
  };
}

}  // namespace mrio::cli
