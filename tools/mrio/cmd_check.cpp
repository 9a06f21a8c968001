// mrio check: read and validate a dataset folder, print what it holds.
#include <cstdio>
#include <iostream>
#include <memory>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

Runner register_check(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto repair = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("check", "Validate a dataset folder strictly and summarise it");
  cmd->add_option("DIR", *dir, "Dataset folder")->required();
  cmd->add_flag("--repair", *repair,
                "First cut a recording's torn tail in place (partial last lines, detections of a frame whose row "
                "was never written)");
  return [dir, repair]() {
    if (*repair) {
      const DatasetRepair r = repair_dataset_tail(*dir);
      if (r.changed()) {
        std::printf(
            "%s: repaired: cut %zu + %zu + %zu bytes of partial lines (imu.csv, radar_frames.csv, radar.csv), "
            "dropped %zu detection rows of an unfinished frame\n",
            dir->c_str(), r.imu_bytes_cut, r.frames_bytes_cut, r.radar_bytes_cut, r.orphan_detections);
      } else {
        std::printf("%s: nothing to repair\n", dir->c_str());
      }
    }
    Dataset ds;
    try {
      ds = read_dataset(*dir);
    } catch (const ParseError& e) {
      if (*repair) throw;
      throw Error(std::string(e.what()) + "\n(a recording cut mid-write? 'mrio check --repair' drops its torn tail)");
    }
    std::size_t points = 0, empty = 0;
    for (const auto& s : ds.radar) {
      points += s.detections.size();
      empty += s.detections.empty() ? 1 : 0;
    }
    std::printf("%s: ok (format %d, source %s)\n", dir->c_str(), ds.info.format_version, ds.info.source.c_str());
    std::printf("  imu: %zu samples", ds.imu.size());
    if (ds.imu.size() > 1) {
      const double span = ns_to_seconds(ds.imu.back().t - ds.imu.front().t);
      std::printf(" over %.3f s (%.1f Hz)", span, static_cast<double>(ds.imu.size() - 1) / span);
    }
    std::printf("\n  radar: %zu frames, %zu detections (%.1f per frame), %zu empty frames\n", ds.radar.size(), points,
                ds.radar.empty() ? 0.0 : static_cast<double>(points) / static_cast<double>(ds.radar.size()), empty);
    if (!ds.baro.empty()) {
      const double span = ns_to_seconds(ds.baro.back().t - ds.baro.front().t);
      std::printf("  baro: %zu samples", ds.baro.size());
      if (ds.baro.size() > 1) std::printf(" over %.3f s (%.1f Hz)", span, static_cast<double>(ds.baro.size() - 1) / span);
      std::printf("\n");
    }
    if (ds.groundtruth) {
      std::printf("  groundtruth: %zu poses, path length %.3f m\n", ds.groundtruth->size(),
                  ds.groundtruth->path_length());
    } else {
      std::printf("  groundtruth: none\n");
    }
    return 0;
  };
}

}  // namespace mrio::cli
