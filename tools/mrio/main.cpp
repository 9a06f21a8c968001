// mrio: the milli-rio command line. Thin: it parses options and wires the libraries together.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>

#include "tools/mrio/commands.hpp"

namespace {
/// `mrio train-motion ...` runs mrio-train-motion beside this mrio (libtorch lives there: loading it costs
/// every other command about a second). Returns only if it cannot be run.
int exec_train_motion(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string helper = (self.parent_path() / "mrio-train-motion").string();
  execv(helper.c_str(), argv);  // argv[0] stays what the user typed, for the usage lines
  std::cerr << "mrio train-motion: cannot run " << helper << " (" << std::strerror(errno)
            << "): it is built where libtorch is installed (libtorch-dev; tools/install-deps)\n";
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "train-motion") {
    // argv[1] stays: mrio-train-motion parses the same command line.
    return exec_train_motion(argv);
  }
  CLI::App app{"mrio: radar-inertial odometry testbed (Milli-RIO)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mrio 0.1.0");
  std::map<std::string, mrio::cli::Runner> runners;
  runners["eval"] = mrio::cli::register_eval(app);
  runners["check"] = mrio::cli::register_check(app);
  runners["simulate"] = mrio::cli::register_simulate(app);
  runners["run"] = mrio::cli::register_run(app);
  runners["import-tlv"] = mrio::cli::register_import_tlv(app);
  runners["emulate"] = mrio::cli::register_emulate(app);
  runners["live"] = mrio::cli::register_live(app);
  runners["import-rosbag"] = mrio::cli::register_import_rosbag(app);
  runners["export-rosbag"] = mrio::cli::register_export_rosbag(app);
  runners["sweep"] = mrio::cli::register_sweep(app);
  runners["sweep-merge"] = mrio::cli::register_sweep_merge(app);
  runners["sweep-status"] = mrio::cli::register_sweep_status(app);
  runners["sweep-plot"] = mrio::cli::register_sweep_plot(app);
  runners["plot"] = mrio::cli::register_plot(app);
  runners["calibrate"] = mrio::cli::register_calibrate(app);
  runners["phase-calibrate"] = mrio::cli::register_phase_calibrate(app);
  runners["config"] = mrio::cli::register_config(app);
  runners["stats"] = mrio::cli::register_stats(app);
  // Listed in the help; run by mrio-train-motion (above, before parsing, so that its own help is shown).
  app.add_subcommand("train-motion", "Train the learned motion model (bi-LSTM) on simulated runs (mrio-train-motion)")
      ->allow_extras();
  runners["train-motion"] = [argv] { return exec_train_motion(argv); };
  return mrio::cli::run_commands(app, runners, argc, argv);
}
