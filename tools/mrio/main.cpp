// mrio: the milli-rio command line. Thin: it parses options and wires the libraries together.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <map>

#include "estimator/error.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {
namespace {
std::string& stored_command_line() {
  static std::string line;
  return line;
}
}  // namespace
const std::string& command_line() {
  return stored_command_line();
}
void set_command_line(int argc, char** argv) {
  std::string& line = stored_command_line();
  line.clear();
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool plain = !a.empty() && a.find_first_of(" \t'\"$\\") == std::string::npos;
    std::string quoted = "'";
    for (char ch : a) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    line += (i ? " " : "") + (plain ? a : quoted + "'");
  }
}
}  // namespace mrio::cli

int main(int argc, char** argv) {
  mrio::cli::set_command_line(argc, argv);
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
#ifdef MRIO_HAVE_TORCH
  runners["train-motion"] = mrio::cli::register_train_motion(app);
#endif
  if (argc < 2) {
    std::cerr << app.help();
    return 2;
  }
  // An unknown subcommand is named, with the ones that start like it (CLI11 says only "A subcommand is
  // required").
  if (const std::string first = argv[1]; !first.empty() && first[0] != '-' && !runners.count(first)) {
    std::string like, all;
    for (const auto& [name, run] : runners) {
      all += (all.empty() ? "" : ", ") + name;
      if (name.rfind(first, 0) == 0 || first.rfind(name, 0) == 0) like += (like.empty() ? "" : " or ") + name;
    }
    std::cerr << "mrio: unknown command '" << first << "'" << (like.empty() ? "" : "; did you mean " + like + "?")
              << "\ncommands: " << all << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2, as documented (not CLI11's own codes).
    return app.exit(e) == 0 ? 0 : 2;
  }
  for (CLI::App* sub : app.get_subcommands()) {
    const std::string name = sub->get_name();
    try {
      return runners.at(name)();
    } catch (const mrio::Error& e) {
      std::cerr << "mrio " << name << ": error: " << e.what() << "\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "mrio " << name << ": internal error: " << e.what() << "\n";
      return 3;
    }
  }
  return 0;
}
