// mrio eval: score an estimated trajectory against a reference, as evo's APE does.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "estimator/error.hpp"
#include "estimator/evaluation.hpp"
#include "estimator/evo_archive.hpp"
#include "tools/plot/chart.hpp"
#include "tools/mrio/commands.hpp"
#include "tools/mrio/report.hpp"

namespace mrio::cli {

namespace {

// The file and its folder (a run's estimate.tum says little without its variant's folder).
std::string short_name(const std::string& path) {
  const std::filesystem::path p(path);
  return (p.parent_path().filename() / p.filename()).string();
}

// The matched poses seen from above: the reference and the estimate after the alignment the scores used.
void plot_aligned_pairs(const std::string& path, const AlignedPairs& pairs, const EvalResult& r,
                        const std::string& gt_file, const std::string& est_file) {
  if (pairs.T_world_ref.empty()) throw Error("--plot " + path + ": no matched poses to draw");
  plot::Series ref, est;
  ref.label = "reference: " + short_name(gt_file);
  ref.color = plot::kBlack;
  est.label = "estimate: " + short_name(est_file);
  est.color = plot::kBlue;
  for (std::size_t k = 0; k < pairs.T_world_ref.size(); ++k) {
    ref.x.push_back(pairs.T_world_ref[k].translation().x());
    ref.y.push_back(pairs.T_world_ref[k].translation().y());
    est.x.push_back(pairs.T_world_est[k].translation().x());
    est.y.push_back(pairs.T_world_est[k].translation().y());
  }
  char sub[160];
  std::snprintf(sub, sizeof sub, "%zu matched poses, %s alignment; ATE RMSE %.1f cm", pairs.T_world_ref.size(),
                std::string(to_string(r.alignment)).c_str(), 100.0 * r.ate_trans_m.rmse);
  plot::Chart c("Top view", "x [m]", "y [m]");
  c.add(std::move(ref)).add(std::move(est)).equal_aspect().subtitle(sub);
  c.save(path);
}

}  // namespace

Runner register_eval(CLI::App& app) {
  struct Options {
    std::string gt, est, align = "se3";
    std::string gt_format = "auto", est_format = "auto", gt_times, est_times;
    double max_dt_s = 0.01;
    double t_offset_s = 0.0;
    std::vector<double> segments = {1.0, 2.0, 5.0};
    bool json = false;
    std::string save_results;
    std::string plot;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("eval", "Score an estimated trajectory against ground truth (ATE and RPE)");
  cmd->add_option("--gt", opt->gt, "Reference trajectory (TUM, EuRoC CSV or KITTI poses)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--est", opt->est, "Estimated trajectory (TUM, EuRoC CSV or KITTI poses)")
      ->required()
      ->check(CLI::ExistingFile);
  const auto formats = CLI::IsMember({"auto", "tum", "euroc", "kitti"});
  cmd->add_option("--gt-format", opt->gt_format, "Format of --gt (auto: told by its first pose line)")
      ->check(formats)
      ->capture_default_str();
  cmd->add_option("--est-format", opt->est_format, "Format of --est")->check(formats)->capture_default_str();
  cmd->add_option("--gt-times", opt->gt_times, "KITTI times.txt for a KITTI --gt (one time [s] per pose)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--est-times", opt->est_times, "KITTI times.txt for a KITTI --est")->check(CLI::ExistingFile);
  cmd->add_option("--align", opt->align,
                  "Alignment of the estimate onto the reference (origin-yaw: first positions made equal, the yaw "
                  "alone turned)")
      ->check(CLI::IsMember({"none", "origin", "origin-yaw", "se3", "sim3"}))
      ->capture_default_str();
  cmd->add_option("--max-dt", opt->max_dt_s, "Max timestamp difference to associate poses [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--t-offset", opt->t_offset_s,
                  "Added to the estimate's timestamps before association [s] (e.g. host clock -> sensor clock)")
      ->capture_default_str();
  cmd->add_option("--segments", opt->segments, "Sub-trajectory lengths for the relative error [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the table");
  cmd->add_option("--save-results", opt->save_results,
                  "Also write evo's result archive (a .zip as evo_ape --save_results writes, for evo_res)");
  cmd->add_option("--plot", opt->plot,
                  "Also draw the top view of the matched poses, the estimate aligned onto the reference (.png, .svg "
                  "or .pdf)");
  return [opt]() {
    EvalConfig config;
    config.alignment = *parse_alignment(opt->align);
    config.max_dt = seconds_to_ns(opt->max_dt_s);
    config.rpe_segments_m = opt->segments;
    auto format_of = [](const std::string& name, const std::string& path) {
      const TrajectoryFormat f = *parse_trajectory_format(name);
      return f == TrajectoryFormat::kAuto ? detect_trajectory_format(path) : f;
    };
    const TrajectoryFormat gt_format = format_of(opt->gt_format, opt->gt);
    const TrajectoryFormat est_format = format_of(opt->est_format, opt->est);
    // KITTI poses without times.txt are stamped by index: that pairs with another such file, never with a
    // timestamped one.
    const bool gt_by_index = gt_format == TrajectoryFormat::kKitti && opt->gt_times.empty();
    const bool est_by_index = est_format == TrajectoryFormat::kKitti && opt->est_times.empty();
    if (gt_by_index != est_by_index) {
      std::cerr << "mrio eval: " << (gt_by_index ? "--gt " + opt->gt : "--est " + opt->est)
                << " is KITTI without timestamps and the other trajectory has its own: give "
                << (gt_by_index ? "--gt-times" : "--est-times") << " (KITTI's times.txt)\n";
      return 2;  // a usage error
    }
    const Trajectory gt = read_trajectory(opt->gt, gt_format, opt->gt_times);
    const Trajectory est =
        shifted(read_trajectory(opt->est, est_format, opt->est_times), seconds_to_ns(opt->t_offset_s));
    const AlignedPairs pairs = align_pairs(gt, est, config);
    const EvalResult r = evaluate_pairs(pairs, gt.size(), est.size(), config);
    if (!opt->save_results.empty()) write_evo_ape_archive(opt->save_results, pairs, r, opt->gt, opt->est);
    if (!opt->plot.empty()) plot_aligned_pairs(opt->plot, pairs, r, opt->gt, opt->est);
    if (opt->json) {
      std::cout << eval_json(r).dump(2) << "\n";
    } else {
      std::cout << eval_table(r);
    }
    return 0;
  };
}

}  // namespace mrio::cli
