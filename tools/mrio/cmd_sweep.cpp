// mrio sweep / mrio sweep-merge: association (and any pipeline) parameter sweeps over scenarios and seeds.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "estimator/error.hpp"
#include "tools/mrio/commands.hpp"
#include "tools/plot/figures.hpp"
#include "tools/sweep/slurm.hpp"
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

namespace {
/// `mrio sweep --slurm`: write the job array and merge scripts, submit them (or print them with --dry-run).
int submit_to_slurm(const sweep::Spec& spec, const std::string& out, const sweep::slurm::Options& so, bool dry_run) {
  const sweep::slurm::Plan plan = sweep::slurm::prepare(spec, out, so);
  std::printf("%s: %zu of %zu cells done; %zu of %d shards to run\n", plan.dir.c_str(), plan.done, plan.cells,
              plan.tasks.size(), plan.shards);
  if (plan.cache_from_state)
    std::printf("datasets: %s, as the first submission (--cache or --no-cache to change it)\n",
                plan.cache_dir.empty() ? "none (--no-cache)" : plan.cache_dir.c_str());
  std::printf("wrote %s and %s\n", plan.sweep_script.c_str(), plan.merge_script.c_str());
  if (dry_run) {
    std::printf("would run:\n");
    for (const auto& cmd : sweep::slurm::sbatch_commands(plan)) {
      std::string line;
      for (const auto& a : cmd) line += (line.empty() ? "" : " ") + a;
      std::printf("  %s\n", line.c_str());
    }
    std::printf("\n%s", sweep::slurm::array_script(plan, so).c_str());
    return 0;
  }
  const auto [array_job, merge_job] = sweep::slurm::submit(plan);
  if (!array_job.empty())
    std::printf("submitted job array %s (%zu tasks) and merge job %s after it\n", array_job.c_str(), plan.tasks.size(),
                merge_job.c_str());
  else
    std::printf("every shard is complete: submitted merge job %s\n", merge_job.c_str());
  std::printf("watch it: mrio sweep-status %s\n", plan.dir.c_str());
  return 0;
}

std::string this_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("--slurm: cannot find this mrio's path (/proc/self/exe: " + ec.message() + ")");
  return p.string();
}
}  // namespace

Runner register_sweep(CLI::App& app) {
  struct Options {
    std::string spec, out, shard = "1/1";
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    bool quiet = false, no_figures = false, slurm = false, dry_run = false, no_cache = false;
    std::string cache;
    sweep::slurm::Options so;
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
  cmd->add_option("--cache", opt->cache,
                  "Dataset cache folder: simulations kept by content (scenario files, seed, program) and reused "
                  "across sweeps, shards and resumes [default: OUT/datasets; a --slurm resubmission: the first "
                  "submission's]");
  cmd->add_flag("--no-cache", opt->no_cache, "Simulate every (scenario, seed) again; store nothing")->excludes("--cache");
  CLI::App* s = cmd;
  CLI::Option* slurm = s->add_flag("--slurm", opt->slurm,
                            "Run as a Slurm job array (a task per shard) and a merge job after it; rerun to resume "
                            "only the missing cells. Watch with `mrio sweep-status DIR`");
  s->add_option("--array-size", opt->so.array_size, "Array tasks (shards); default one per cell up to 16")
      ->check(CLI::PositiveNumber)
      ->needs(slurm);
  s->add_option("--partition", opt->so.partition, "Slurm partition")->needs(slurm);
  s->add_option("--time", opt->so.time, "Time limit per task (Slurm's format, e.g. 1:00:00)")->needs(slurm);
  s->add_option("--mem", opt->so.mem, "Memory per task (Slurm's format, e.g. 4G)")->needs(slurm);
  s->add_option("--cpus-per-task", opt->so.cpus_per_task, "CPUs per task (its cells run on as many threads)")
      ->check(CLI::PositiveNumber)
      ->needs(slurm);
  s->add_flag("--dry-run", opt->dry_run, "Write the scripts and print the sbatch commands without submitting")
      ->needs(slurm);
  return [opt]() {
    const sweep::Spec spec = sweep::read_spec(opt->spec);
    const std::string cache =
        opt->no_cache ? "" : fs::absolute(opt->cache.empty() ? (fs::path(opt->out) / "datasets") : fs::path(opt->cache))
                                 .lexically_normal()
                                 .string();
    if (opt->slurm) {
      if (opt->shard != "1/1") throw Error("--shard and --slurm: the job array picks each task's shard");
      opt->so.mrio = this_executable();
      opt->so.cache_dir = cache;  // one cache for every task: each (scenario, seed) is simulated once
      opt->so.cache_given = opt->no_cache || !opt->cache.empty();
      return submit_to_slurm(spec, opt->out, opt->so, opt->dry_run);
    }
    int k = 0, n = 0;
    char tail = 0;
    if (std::sscanf(opt->shard.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 1 || k > n)
      throw Error("--shard '" + opt->shard + "': expected K/N with 1 <= K <= N");
    sweep::RunOptions ro;
    ro.jobs = opt->jobs;
    ro.shard_index = k - 1;
    ro.shard_count = n;
    ro.progress = !opt->quiet;
    ro.cache_dir = cache;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string cells_path = (fs::path(opt->out) / "cells.csv").string();
    const std::size_t before = fs::exists(cells_path) ? sweep::read_cells(cells_path).rows.size() : 0;
    sweep::DatasetCounts datasets;
    const auto rows = sweep::run(spec, opt->out, ro, &datasets);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_outputs(opt->out, spec, sweep::settings(spec), rows, !opt->no_figures);
    const std::size_t ran = rows.size() - std::min(rows.size(), before);
    std::printf("wrote %s/cells.csv (%zu cells), summary.md, report.md; ran %zu cells in %.1f s (%.2f cells/s on %d "
                "jobs); datasets: %zu simulated, %zu from the cache%s%s\n",
                opt->out.c_str(), rows.size(), ran, wall, wall > 0 ? static_cast<double>(ran) / wall : 0.0, ro.jobs,
                datasets.simulated, datasets.from_cache, cache.empty() ? "" : " ", cache.c_str());
    return 0;
  };
}

Runner register_sweep_status(CLI::App& app) {
  struct Options {
    std::string dir;
    bool wait = false;
    double interval_s = 10.0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("sweep-status", "Progress of a sweep submitted with --slurm: cells done, shards, ETA, failures");
  cmd->add_option("DIR", opt->dir, "The sweep's --out folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_flag("--wait", opt->wait, "Print the status until no job of the sweep is queued or running; exit 1 "
                                     "if cells are then missing or unmerged");
  cmd->add_option("--interval", opt->interval_s, "Seconds between two prints with --wait")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [opt]() {
    while (true) {
      const sweep::slurm::Status st = sweep::slurm::status(opt->dir);
      std::fputs(sweep::slurm::format_status(st).c_str(), stdout);
      std::fflush(stdout);
      if (!opt->wait) return 0;
      if (!st.active()) return st.merged ? 0 : 1;
      std::this_thread::sleep_for(std::chrono::duration<double>(opt->interval_s));
    }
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
