#pragma once
/// The `mrio` subcommands. Each registers itself on the app and returns the function that runs it.

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>

namespace mrio::cli {

/// What a registered subcommand runs once its options are parsed; returns the process exit code.
using Runner = std::function<int()>;

/// The commit this mrio was built from ("-dirty": with uncommitted changes; "unknown" outside git).
extern const char* const kBuildCommit;
/// The command line as given (set by main), for the records that runs keep.
const std::string& command_line();
void set_command_line(int argc, char** argv);

/// Records the command line, parses it and runs the chosen subcommand: exit 0 on success (and --help), 1 on
/// a milli-rio Error (printed as "mrio NAME: error: ..."), 2 on a usage error or an unknown command (named
/// with the ones it resembles), 3 on any other exception.
int run_commands(CLI::App& app, const std::map<std::string, Runner>& runners, int argc, char** argv);

Runner register_eval(CLI::App& app);
Runner register_check(CLI::App& app);
Runner register_simulate(CLI::App& app);
Runner register_run(CLI::App& app);
Runner register_import_tlv(CLI::App& app);
Runner register_emulate(CLI::App& app);
Runner register_live(CLI::App& app);
Runner register_import_rosbag(CLI::App& app);
Runner register_export_rosbag(CLI::App& app);
Runner register_sweep(CLI::App& app);
Runner register_sweep_merge(CLI::App& app);
Runner register_sweep_status(CLI::App& app);
Runner register_sweep_plot(CLI::App& app);
Runner register_plot(CLI::App& app);
Runner register_calibrate(CLI::App& app);
Runner register_phase_calibrate(CLI::App& app);
Runner register_config(CLI::App& app);
Runner register_stats(CLI::App& app);
Runner register_train_motion(CLI::App& app);  ///< in mrio-train-motion only (libtorch)

}  // namespace mrio::cli
