// mrio eval: score an estimated trajectory against a reference, as evo's APE does.
#include <iostream>
#include <memory>

#include "estimator/error.hpp"
#include "estimator/evaluation.hpp"
#include "tools/mrio/commands.hpp"
#include "tools/mrio/report.hpp"

namespace mrio::cli {

Runner register_eval(CLI::App& app) {
  struct Options {
    std::string gt, est, align = "se3";
    double max_dt_s = 0.01;
    double t_offset_s = 0.0;
    std::vector<double> segments = {1.0, 2.0, 5.0};
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("eval", "Score an estimated trajectory against ground truth (ATE and RPE)");
  cmd->add_option("--gt", opt->gt, "Reference trajectory, TUM format")->required()->check(CLI::ExistingFile);
  cmd->add_option("--est", opt->est, "Estimated trajectory, TUM format")->required()->check(CLI::ExistingFile);
  cmd->add_option("--align", opt->align, "Alignment of the estimate onto the reference")
      ->check(CLI::IsMember({"none", "origin", "se3", "sim3"}))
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
  return [opt]() {
    EvalConfig config;
    config.alignment = *parse_alignment(opt->align);
    config.max_dt = seconds_to_ns(opt->max_dt_s);
    config.rpe_segments_m = opt->segments;
    const Trajectory gt = read_tum(opt->gt);
    const Trajectory est = shifted(read_tum(opt->est), seconds_to_ns(opt->t_offset_s));
    const EvalResult r = evaluate(gt, est, config);
    if (opt->json) {
      std::cout << eval_json(r).dump(2) << "\n";
    } else {
      std::cout << eval_table(r);
    }
    return 0;
  };
}

}  // namespace mrio::cli
