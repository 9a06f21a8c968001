// mrio: the milli-rio command line. Thin: it parses options and wires the libraries together.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <map>

#include "estimator/error.hpp"
#include "tools/mrio/commands.hpp"

int main(int argc, char** argv) {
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
  runners["sweep"] = mrio::cli::register_sweep(app);
  runners["sweep-merge"] = mrio::cli::register_sweep_merge(app);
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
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
