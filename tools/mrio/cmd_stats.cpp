// mrio stats: the radar clouds' statistics of one or more datasets side by side (a recording against a
// simulation of it): estimator/cloud_stats.hpp, defined in docs/simulator.md.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "estimator/cloud_stats.hpp"
#include "estimator/dataset.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

Runner register_stats(CLI::App& app) {
  struct Options {
    std::vector<std::string> dirs;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "stats", "Radar cloud statistics of datasets side by side (a real recording against its simulation)");
  cmd->add_option("DATASET", opt->dirs, "Dataset folders (mrio simulate, import-rosbag, import-tlv, live)")
      ->required()
      ->check(CLI::ExistingDirectory);
  return [opt]() {
    std::vector<std::string> names;
    std::vector<CloudStats> stats;
    for (const auto& d : opt->dirs) {
      const std::string name = std::filesystem::path(d).lexically_normal().filename().string();
      names.push_back(name.empty() ? d : name);
      stats.push_back(compute_cloud_stats(read_dataset(d)));
    }
    std::fputs(format_cloud_stats(names, stats).c_str(), stdout);
    return 0;
  };
}

}  // namespace mrio::cli
