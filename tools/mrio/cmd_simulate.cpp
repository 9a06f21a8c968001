// mrio simulate: scenario in, dataset out (plus the resolved scenario and a top-view picture).
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <thread>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "sim/scenario.hpp"
#include "tools/plot/figures.hpp"
#include "tools/mrio/commands.hpp"
#include "tools/progress/progress.hpp"

namespace mrio::cli {

Runner register_simulate(CLI::App& app) {
  struct Options {
    std::string scenario, out;
    std::uint64_t seed = 0;
    int threads = 0;
    bool png = true, quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("simulate", "Simulate a scenario into a dataset folder (radar, IMU, ground truth)");
  cmd->add_option("SCENARIO", opt->scenario, "Scenario YAML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output dataset folder")->required();
  cmd->add_option("--seed", opt->seed, "Seed replacing the scenario's (0: keep the scenario's)");
  cmd->add_option("--threads", opt->threads,
                  "Threads rendering radar frames (0: all cores); output does not depend on it");
  cmd->add_flag("!--no-figures,!--no-png", opt->png, "Skip the top-view figure (topview.png, .svg, .pdf)");
  cmd->add_flag("--quiet", opt->quiet, "No progress line on stderr");
  return [opt]() {
    const sim::Scenario scenario = sim::load_scenario(opt->scenario);
    const int threads =
        opt->threads > 0 ? opt->threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    sim::SimulationResult r;
    {
      ProgressLine line("simulate " + scenario.name + ": frames", !opt->quiet);
      r = sim::simulate(scenario, threads, opt->seed,
                        std::ref(line));
    }
    write_dataset(opt->out, r.dataset);
    // The IMU's noise as Kalibr describes an IMU, for other estimators run on this dataset.
    write_kalibr_imu((std::filesystem::path(opt->out) / "imu.yaml").string(), r.dataset.info.imu);
    sim::Scenario resolved = scenario;
    if (opt->seed) resolved.seed = opt->seed;
    {
      std::ofstream f(std::filesystem::path(opt->out) / "scenario.yaml");
      f << "# Resolved scenario (every default filled in) as simulated by mrio simulate\n"
        << sim::resolved_yaml(resolved);
      if (!f) throw Error(opt->out + "/scenario.yaml: write failed");
    }
    std::size_t points = 0;
    std::array<std::size_t, static_cast<std::size_t>(SourceKind::kActor) + 1> by_kind{};  // by SourceKind (kActor last)
    for (const auto& s : r.dataset.radar) {
      points += s.detections.size();
      for (const auto& d : s.detections)
        if (d.truth) ++by_kind[static_cast<std::size_t>(d.truth->source)];
    }
    auto count = [&](SourceKind k) { return by_kind[static_cast<std::size_t>(k)]; };
    const std::size_t ghosts = count(SourceKind::kMultipath) + count(SourceKind::kSidelobe);
    const std::size_t noise = count(SourceKind::kNoise), near = count(SourceKind::kNearField),
                      actor = count(SourceKind::kActor);
    if (opt->png) {
      std::vector<int> frames;
      const int n = static_cast<int>(r.dataset.radar.size());
      for (int k = 1; k <= 5; ++k) frames.push_back(k * n / 6);
      plot::write_simulation_topview((std::filesystem::path(opt->out) / "topview").string(), r.scene.name,
                                     sim::outline_edges(r.scene), r.dataset, frames, r.walker_paths);
    }
    const double n_frames = static_cast<double>(r.dataset.radar.size());
    std::printf("%s: %zu radar frames, %zu IMU samples, %.1f s, path %.2f m\n", scenario.name.c_str(),
                r.dataset.radar.size(), r.dataset.imu.size(),
                ns_to_seconds(r.dataset.radar.back().t - r.dataset.radar.front().t),
                r.dataset.groundtruth->path_length());
    auto pct = [&](std::size_t k) { return points ? 100.0 * static_cast<double>(k) / static_cast<double>(points) : 0.0; };
    std::printf("  points per frame %.1f, ghosts %.1f%%, noise %.1f%%", static_cast<double>(points) / n_frames,
                pct(ghosts), pct(noise));
    if (scenario.radar.phenomena.near_field) std::printf(", near field %.1f%%", pct(near));
    if (scenario.walkers.count > 0) std::printf(", %d walkers %.1f%%", scenario.walkers.count, pct(actor));
    if (scenario.radar.phenomena.false_alarms && scenario.radar.false_alarm_model == sim::FalseAlarmModel::kCfar)
      std::printf(", receiver-noise cells near the CFAR threshold %.3g a frame", r.noise_candidates_per_frame);
    std::printf("\n");
    std::printf("  radar: %d rays per frame, %.0f frames/s on %d threads\n", r.rays_per_frame, n_frames / r.seconds,
                threads);
    std::printf("  wrote %s\n", opt->out.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
