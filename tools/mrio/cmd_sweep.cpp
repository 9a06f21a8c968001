// mrio sweep / mrio sweep-merge: association (and any pipeline) parameter sweeps over scenarios and seeds.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "estimator/error.hpp"
#include "tools/mrio/commands.hpp"
#include "tools/sweep/sweep.hpp"

namespace mrio::cli {

namespace fs = std::filesystem;

namespace {
void write_summary(const std::string& dir, const sweep::Spec& spec, const std::vector<sweep::Setting>& sets,
                   const std::vector<sweep::CellResult>& rows) {
  const std::string text = sweep::summary(spec, sets, rows);
  std::ofstream((fs::path(dir) / "summary.md").string()) << text;
  std::fputs(text.c_str(), stdout);
}
}  // namespace

Runner register_sweep(CLI::App& app) {
  struct Options {
    std::string spec, out, shard = "1/1";
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sweep", "Sweep pipeline parameters over scenarios and seeds (resumable)");
  cmd->add_option("SPEC", opt->spec, "Sweep spec YAML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output folder (cells.csv, summary.md); rerun to resume")->required();
  cmd->add_option("--jobs", opt->jobs, "Cells run in parallel")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--shard", opt->shard, "Run only slice K of N (K/N), e.g. one task of a job array")
      ->capture_default_str();
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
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
    write_summary(opt->out, spec, sweep::settings(spec), rows);
    std::printf("wrote %s/cells.csv (%zu cells) and %s/summary.md\n", opt->out.c_str(), rows.size(), opt->out.c_str());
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
    write_summary(opt->out, spec, sets, merged.rows);
    const std::size_t total = sweep::cells(spec, sets.size()).size();
    std::printf("merged %zu files: %zu of %zu cells into %s/cells.csv\n", files.size(), merged.rows.size(), total,
                opt->out.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
