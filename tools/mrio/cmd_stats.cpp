// mrio stats: the radar clouds' statistics of one or more datasets side by side (a recording against a
// simulation of it): estimator/cloud_stats.hpp, defined in docs/simulator.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "estimator/cloud_stats.hpp"
#include "estimator/dataset.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

namespace {

// One dataset's statistics, every field of CloudStats under its own name (units in the name); null where the
// table prints "-" (no data for it, or a quantisation step unknown).
nlohmann::json stats_json(const std::string& name, const std::string& dir, const CloudStats& s) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"dataset", name},
          {"path", dir},
          {"frames", s.frames},
          {"frames_moving", s.frames_moving},
          {"frames_still", s.frames_still},
          {"points", s.points},
          {"points_per_frame_moving", num(s.points_per_frame_moving)},
          {"points_per_frame_still", num(s.points_per_frame_still)},
          {"median_range_moving_m", num(s.median_range_moving_m)},
          {"azimuth_sd_moving_deg", num(s.azimuth_sd_moving_deg)},
          {"elevation_sd_moving_deg", num(s.elevation_sd_moving_deg)},
          {"doppler_residual_rms_mps", num(s.doppler_residual_rms_mps)},
          {"outlier_share_moving", num(s.outlier_share_moving)},
          {"outliers_clustered", num(s.outliers_clustered)},
          {"persistence_still", num(s.persistence_still)},
          {"persistence_moving", num(s.persistence_moving)},
          {"off_zero_share_still", num(s.off_zero_share_still)},
          {"doppler_bin_mps", num(s.doppler_bin_mps)},
          {"doppler_bin_inferred", s.doppler_bin_inferred},
          {"snr_floor_db", num(s.snr_floor_db)},
          {"median_snr_above_floor_moving_db", num(s.median_snr_above_floor_moving_db)},
          {"share_within_3db_of_floor_moving", num(s.share_within_3db_of_floor_moving)},
          {"near_share", num(s.near_share)},
          {"range_step_m", num(s.range_step_m)},
          {"range_step_inferred", s.range_step_inferred},
          {"range_pair_share", num(s.range_pair_share)}};
}

}  // namespace

Runner register_stats(CLI::App& app) {
  struct Options {
    std::vector<std::string> dirs;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "stats", "Radar cloud statistics of datasets side by side (a real recording against its simulation)");
  cmd->add_option("DATASET", opt->dirs, "Dataset folders (mrio simulate, import-rosbag, import-tlv, live)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--json", opt->json,
                "A JSON array, one object per dataset with every statistic by name (null where there is no data), "
                "instead of the table");
  return [opt]() {
    std::vector<std::string> names;
    std::vector<CloudStats> stats;
    for (const auto& d : opt->dirs) {
      const std::string name = std::filesystem::path(d).lexically_normal().filename().string();
      names.push_back(name.empty() ? d : name);
      stats.push_back(compute_cloud_stats(read_dataset(d)));
    }
    if (opt->json) {
      nlohmann::json out = nlohmann::json::array();
      for (std::size_t i = 0; i < stats.size(); ++i) out.push_back(stats_json(names[i], opt->dirs[i], stats[i]));
      std::printf("%s\n", out.dump(2).c_str());
    } else {
      std::fputs(format_cloud_stats(names, stats).c_str(), stdout);
    }
    return 0;
  };
}

}  // namespace mrio::cli
