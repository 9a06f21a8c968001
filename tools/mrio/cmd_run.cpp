// mrio run: the odometry pipeline on a dataset folder or a scenario (simulated in-process), every variant
// side by side, scored against ground truth when there is one.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "estimator/config_schema.hpp"
#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "estimator/runner.hpp"
#include "sim/scenario.hpp"
#include "tools/mrio/commands.hpp"
#include "tools/mrio/report.hpp"
#include "tools/plot/figures.hpp"
#include "tools/progress/progress.hpp"

namespace mrio::cli {

namespace fs = std::filesystem;

bool associates(const RunResult& r) {
  return r.config.registration.enabled && r.config.registration.use_association;
}

nlohmann::json health_json(const HealthReport& h) {
  nlohmann::json updaters = nlohmann::json::object();
  for (const auto& u : h.updaters) {
    nlohmann::json refused = nlohmann::json::object();
    for (const auto& [reason, n] : u.refused) refused[reason] = n;
    nlohmann::json fallbacks = nlohmann::json::object();
    for (const auto& [reason, n] : u.fallbacks) fallbacks[reason] = n;
    nlohmann::json nis = nullptr;
    if (u.nis_count > 0)
      nis = {{"count", u.nis_count},
             {"mean", u.nis_mean()},
             {"dof_mean", u.dof_mean()},
             {"mean_interval_99", {u.nis_mean_low_99(), u.nis_mean_high_99()}},
             {"fraction_inside_95", u.fraction_inside_95()},
             {"inconsistent", u.nis_inconsistent()}};
    updaters[u.name] = {{"attempted", u.attempted},
                        {"accepted", u.accepted},
                        {"refused", refused},
                        {"fallbacks", fallbacks},
                        {"max_refused_in_a_row", u.max_refused_in_a_row},
                        {"nis", nis}};
  }
  return {{"updaters", updaters},
          {"nis_flag", h.nis_flag},
          {"diverged", h.diverged},
          {"diverged_at_s", h.diverged ? nlohmann::json(ns_to_seconds(h.diverged_at)) : nlohmann::json(nullptr)},
          {"divergence", h.divergence},
          {"motion_model_fallback", h.motion_fallback ? nlohmann::json{{"at_s", ns_to_seconds(h.motion_fallback_at)},
                                                                       {"reason", h.motion_fallback_reason}}
                                                      : nlohmann::json(nullptr)},
          {"warnings", h.warnings}};
}

nlohmann::json run_json(const RunResult& r) {
  nlohmann::json j = r.evaluated ? eval_json(r.eval) : nlohmann::json::object();
  j["drift_pct"] = r.drift_pct;
  j["frames"] = r.poses.size();
  // Only the variants that associate scans report on it (null for imu-only).
  if (associates(r))
    j["association"] = {{"has_truth", r.association.has_truth},
                        {"precision", r.association.precision},
                        {"recall", r.association.recall},
                        {"ghost_fraction", r.association.ghost_fraction},
                        {"matches_per_frame", r.association.matches_per_frame}};
  else
    j["association"] = nullptr;
  j["health"] = health_json(r.health);
  {
    // The filter's final estimate of its slow blocks: an online calibration where those blocks are on.
    const NavState& x = r.final_state;
    const Eigen::Quaterniond& q = x.q_body_radar;
    nlohmann::json blocks = nlohmann::json::array();
    for (StateBlock b : r.layout.blocks()) blocks.push_back(std::string(block_name(b)));
    j["final_state"] = {{"estimated_blocks", blocks},
                        {"gyro_bias_radps", {x.b_g.x(), x.b_g.y(), x.b_g.z()}},
                        {"accel_bias_mps2", {x.b_a.x(), x.b_a.y(), x.b_a.z()}},
                        {"radar_time_offset_s", x.time_offset_s},
                        {"baro_bias_m", x.baro_bias_m},
                        {"map_height_m", x.map_height_m},
                        {"map_climb", x.map_climb},
                        {"floor_height_m", x.floor_height_m},
                        {"T_body_radar",
                         {{"translation", {x.p_body_radar.x(), x.p_body_radar.y(), x.p_body_radar.z()}},
                          {"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}}}}};
  }
  j["latency_ms"] = {{"p50", r.latency_p50_ms}, {"p99", r.latency_p99_ms}, {"max", r.latency_max_ms}};
  const PipelineStats& s = r.stats;
  j["stats"] = {{"scans", s.scans},
                {"empty_scans", s.empty_scans},
                {"non_finite_points", s.non_finite_points},
                {"out_of_order_scans", s.out_of_order_scans},
                {"scans_ahead_of_imu", s.scans_ahead_of_imu},
                {"out_of_order_imu", s.out_of_order_imu},
                {"non_finite_imu", s.non_finite_imu},
                {"imu_gaps", s.imu_gaps},
                {"matcher_failures", s.matcher_failures},
                {"gated_updates", s.gated_updates},
                {"keyframes", s.keyframes},
                {"doppler_updates", s.doppler_updates},
                {"standstill_updates", s.standstill_updates},
                {"learned_velocity_updates", s.learned_velocity_updates},
                {"baro_updates", s.baro_updates},
                {"non_finite_baro", s.non_finite_baro},
                {"out_of_order_baro", s.out_of_order_baro}};
  return j;
}

std::string run_table(const std::vector<RunResult>& runs) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-16s %10s %10s %10s %10s %10s %9s %9s %8s %8s\n", "variant", "mean cm", "median cm",
                "std cm", "RMSE cm", "rot RMSE", "drift %", "assoc P", "p50 ms", "p99 ms");
  out += buf;
  for (const auto& r : runs) {
    char precision[32] = "-";  // no association ran (imu-only)
    if (associates(r)) std::snprintf(precision, sizeof precision, "%.3f", r.association.precision);
    if (r.evaluated) {
      std::snprintf(buf, sizeof buf, "%-16s %10.2f %10.2f %10.2f %10.2f %10.2f %9.2f %9s %8.2f %8.2f\n",
                    r.variant.c_str(), 100 * r.eval.ate_trans_m.mean, 100 * r.eval.ate_trans_m.median,
                    100 * r.eval.ate_trans_m.std, 100 * r.eval.ate_trans_m.rmse, r.eval.ate_rot_deg.rmse, r.drift_pct,
                    precision, r.latency_p50_ms, r.latency_p99_ms);
    } else {
      std::snprintf(buf, sizeof buf, "%-16s %10s %10s %10s %10s %10s %9s %9s %8.2f %8.2f\n", r.variant.c_str(), "-",
                    "-", "-", "-", "-", "-", precision, r.latency_p50_ms, r.latency_p99_ms);
    }
    out += buf;
  }
  return out;
}

void write_run_report(const std::string& out, const std::string& input, const std::string& align, const Dataset& ds,
                      const std::vector<RunResult>& runs, const std::string& table,
                      const std::vector<std::string>& figures) {
  std::ostringstream r;
  std::size_t points = 0;
  for (const auto& s : ds.radar) points += s.detections.size();
  // Where the numbers come from: when, which build, which command, and the dataset's own record (its
  // scenario and seed for a simulation).
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  r << "# mrio run: " << input << "\n\n"
    << "Run " << when << " by mrio " << kBuildCommit << ": `" << command_line() << "`";
  bool first = true;
  for (const auto& [key, value] : ds.info.provenance) {
    r << (first ? "; dataset " : ", ") << key << " " << value;
    first = false;
  }
  r << ".\n\n"
    << ds.radar.size() << " radar frames (" << points << " points), " << ds.imu.size() << " IMU samples, "
    << (ds.baro.empty() ? std::string() : std::to_string(ds.baro.size()) + " barometer samples, ") << "source "
    << ds.info.source
    << (ds.groundtruth ? "; scored against the ground truth, alignment " + align : "; no ground truth") << ".\n\n"
    << "Translational ATE in cm, rotational RMSE in deg, drift in % of the path, association precision against "
       "simulation truth, per-frame latency:\n\n```\n"
    << table
    << "```\n\n| variant | frames | matched | gated | matcher failures | keyframes | assoc recall | ghosts accepted |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& v : runs) {
    std::size_t matched = 0;
    for (const auto& p : v.poses) matched += p.matched ? 1 : 0;
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %zu | %zu | %zu | %zu | %zu | %.3f | %.3f |\n", v.variant.c_str(),
                  v.poses.size(), matched, static_cast<std::size_t>(v.stats.gated_updates),
                  static_cast<std::size_t>(v.stats.matcher_failures), static_cast<std::size_t>(v.stats.keyframes),
                  v.association.recall, v.association.ghost_fraction);
    r << buf;
  }
  r << "\nFilter health: per updater, updates accepted of attempted, refusals by reason, and the mean NIS "
       "(normalised innovation squared) against its 99% interval for a consistent filter, with the share of "
       "innovations inside their 95% interval; \"formed weaker\" counts the attempts made the fallback way (the "
       "registration on all points where the associated ones were too few or badly spread).\n\n"
    << "| variant | updater | accepted / attempted | refused | formed weaker | NIS mean | 99% interval | inside 95% |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& v : runs) {
    for (const auto& u : v.health.updaters) {
      const auto counts = [](const std::map<std::string, int>& by_reason) {
        std::string text;
        for (const auto& [reason, n] : by_reason) text += (text.empty() ? "" : ", ") + reason + " " + std::to_string(n);
        return text.empty() ? std::string("-") : text;
      };
      const std::string refused = counts(u.refused), weaker = counts(u.fallbacks);
      char buf[480];
      if (u.nis_count > 0)
        std::snprintf(buf, sizeof buf, "| %s | %s | %d / %d | %s | %s | %.2f%s | %.2f-%.2f | %.0f%% |\n",
                      v.variant.c_str(), u.name.c_str(), u.accepted, u.attempted, refused.c_str(), weaker.c_str(),
                      u.nis_mean(), u.nis_inconsistent() ? " (!)" : "", u.nis_mean_low_99(), u.nis_mean_high_99(),
                      100 * u.fraction_inside_95());
      else
        std::snprintf(buf, sizeof buf, "| %s | %s | %d / %d | %s | %s | - | - | - |\n", v.variant.c_str(),
                      u.name.c_str(), u.accepted, u.attempted, refused.c_str(), weaker.c_str());
      r << buf;
    }
  }
  bool warned = false;
  for (const auto& v : runs)
    for (const auto& w : v.health.warnings) {
      if (!warned) r << "\nWarnings:\n\n";
      warned = true;
      r << "- **" << v.variant << "**: " << w << "\n";
    }
  r << "\n";
  // The PNGs shown; their SVG and PDF copies (for papers) linked beside them.
  for (const auto& f : figures) {
    const fs::path p(f);
    if (p.extension() != ".png") continue;
    const std::string name = p.filename().string(), stem = p.stem().string();
    r << "![" << name << "](" << name << ")\n";
    for (const char* ext : {".svg", ".pdf"})
      if (std::find(figures.begin(), figures.end(), (p.parent_path() / (stem + ext)).string()) != figures.end())
        r << " [" << stem << ext << "](" << stem << ext << ")";
    r << "\n\n";
  }
  r << "Files: `metrics.json`, `<variant>/estimate.tum`, `<variant>/config.yaml` (rerun with `--config`), "
       "`<variant>/calibration.yaml` where the time offset or extrinsic was estimated (rerun with `--calibration`), "
       "`<variant>/registered_points.csv` (also as `map.pcd` and `map.ply`), `<variant>/association_frame.csv`.\n";
  std::ofstream(fs::path(out) / "report.md") << r.str();
}

Runner register_run(CLI::App& app) {
  struct Options {
    std::string input, out, config, calibration;
    std::vector<std::string> variants = known_variants();
    std::uint64_t seed = 0;
    bool no_figures = false, quiet = false;
    std::string align = "origin";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Run the odometry pipeline (all variants) on a dataset or a scenario");
  cmd->add_option("INPUT", opt->input, "Dataset folder, or scenario YAML (simulated in-process)")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->add_option("--variant", opt->variants,
                  "Variants to run (milli-rio milli-rio-doppler icp cv imu-only no-association doppler-imu)")
      ->capture_default_str();
  std::string sections;
  for (const std::string& s : pipeline_config_sections()) sections += (sections.empty() ? "" : ", ") + s;
  cmd->add_option("--config", opt->config,
                  "Pipeline parameters YAML (sections " + sections + "; docs/pipeline-config.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--calibration", opt->calibration,
                  "mrio calibrate's calibration.yaml: its T_body_radar and radar_time_offset_s seed the rig and the "
                  "time offset (estimated online with state.extrinsic / state.time_offset)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", opt->seed, "Seed replacing the scenario's (scenario input only)");
  cmd->add_option("--align", opt->align,
                  "Alignment for the scores (origin: first poses made equal, the odometry convention; origin-yaw: "
                  "first positions made equal and the yaw alone turned, the visual-inertial convention)")
      ->check(CLI::IsMember({"none", "origin", "origin-yaw", "se3", "sim3"}))
      ->capture_default_str();
  cmd->add_flag("--no-figures", opt->no_figures, "Skip the figures (PNG, SVG, PDF; report.md keeps the tables)");
  cmd->add_flag("--quiet", opt->quiet, "No progress line on stderr");
  return [opt]() {
    for (const auto& v : opt->variants) variant_config(v);  // an unknown variant fails before any work
    Dataset ds;
    if (fs::is_directory(opt->input)) {
      ds = read_dataset(opt->input);
    } else {
      const sim::Scenario s = sim::load_scenario(opt->input);
      ProgressLine line("simulate " + s.name + ": frames", !opt->quiet);
      ds = sim::simulate(s, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), opt->seed,
                         std::ref(line))
               .dataset;
    }
    // Defaults, then what the dataset says (rig, IMU noise), then the calibration, then the user's config;
    // the variant last.
    const PipelineConfig base = run_base_config(ds, opt->calibration, opt->config);
    EvalConfig eval;
    eval.alignment = *parse_alignment(opt->align);
    fs::create_directories(opt->out);
    if (ds.groundtruth) write_tum((fs::path(opt->out) / "groundtruth.tum").string(), *ds.groundtruth);
    std::vector<RunResult> runs;
    nlohmann::json variants = nlohmann::json::object();
    std::string resolved;
    for (const auto& v : opt->variants) {
      const PipelineConfig c = variant_config(v, base);
      RunResult r;
      {
        ProgressLine line("run " + v + ": scans", !opt->quiet);
        r = run_dataset(ds, c, eval, std::ref(line));
      }
      for (const auto& w : r.health.warnings) std::cerr << "warning: " << v << ": " << w << "\n";
      const fs::path dir = fs::path(opt->out) / v;
      fs::create_directories(dir);
      write_tum((dir / "estimate.tum").string(), r.estimate);
      {
        std::ofstream f(dir / "config.yaml");
        f << "# Resolved pipeline configuration of variant " << v << " (readable by --config)\n"
          << pipeline_config_yaml(c);
      }
      if (r.layout.has(StateBlock::kTimeOffset) || r.layout.has(StateBlock::kExtrinsicRotation)) {
        // An online calibration: its result in mrio calibrate's format, for --calibration.
        std::string estimated;
        for (StateBlock b :
             {StateBlock::kTimeOffset, StateBlock::kExtrinsicRotation, StateBlock::kExtrinsicTranslation})
          if (r.layout.has(b)) estimated += (estimated.empty() ? "" : ", ") + std::string(block_name(b));
        write_calibration((dir / "calibration.yaml").string(), calibration_of(r.final_state),
                          {"mrio run " + opt->input + ", variant " + v + ": the filter's state after the last scan (" +
                           estimated + " estimated online; the rest as it started)"});
      }
      plot::write_run_extras(dir.string(), ds, r);
      variants[v] = run_json(r);
      runs.push_back(std::move(r));
    }
    nlohmann::json metrics = {{"input", opt->input}, {"alignment", opt->align}, {"variants", variants}};
    std::ofstream(fs::path(opt->out) / "metrics.json") << metrics.dump(2) << "\n";
    const std::string table = run_table(runs);
    std::cout << table;
    if (!ds.groundtruth) std::cout << "(no ground truth in the input: accuracy not scored)\n";
    std::vector<std::string> figures;
    if (!opt->no_figures) figures = plot::write_run_figures(opt->out, opt->variants.front());
    write_run_report(opt->out, opt->input, opt->align, ds, runs, table, figures);
    std::cout << "wrote " << opt->out << "\n";
    return 0;
  };
}

}  // namespace mrio::cli
