// mrio-train-motion: `mrio train-motion`, in its own executable so that only it loads libtorch (about a
// second at start). mrio runs it for `mrio train-motion ...`; it takes the same command line.
#include <CLI/CLI.hpp>

#include <map>

#include "tools/mrio/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mrio train-motion: train the learned motion model"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mrio 0.1.0");
  std::map<std::string, mrio::cli::Runner> runners;
  runners["train-motion"] = mrio::cli::register_train_motion(app);
  return mrio::cli::run_commands(app, runners, argc, argv);
}
