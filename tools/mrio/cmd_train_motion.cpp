// mrio train-motion: trains the learned motion model (bi-LSTM, libtorch) on simulated runs and writes the
// model file the estimator reads. Built only where libtorch is installed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "estimator/error.hpp"
#include "tools/motion_train/trainer.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

namespace {
/// What the filter gains: the translation error over one interval on held-out runs, the network against
/// constant velocity from the same (noisy) velocity input.
void report_heldout(const LstmMotionNet& net, const motion_train::Samples& va, const motion_train::SampleConfig& sc) {
  double se_net = 0, se_cv = 0, se_zero = 0;
  std::size_t m = 0;
  const std::size_t stride = std::max<std::size_t>(1, va.n / 3000);
  for (std::size_t i = 0; i < va.n; i += stride, ++m) {
    const Eigen::Vector3d v = va.extra_of(i);
    const Eigen::Vector3d dp(va.y[i * 6], va.y[i * 6 + 1], va.y[i * 6 + 2]);
    se_net += (net.predict(va.window_of(i), v).head<3>() - dp).squaredNorm();
    se_cv += (v * sc.interval_s - dp).squaredNorm();
    se_zero += dp.squaredNorm();
  }
  std::printf(
      "held-out translation error per %.0f ms step (%zu samples): network %.2f mm, constant velocity %.2f mm "
      "(no motion: %.2f mm)\n",
      1e3 * sc.interval_s, m, 1e3 * std::sqrt(se_net / m), 1e3 * std::sqrt(se_cv / m), 1e3 * std::sqrt(se_zero / m));
}
}  // namespace

Runner register_train_motion(CLI::App& app) {
  struct Options {
    std::vector<std::string> scenarios, val;
    std::string out;
    motion_train::TrainConfig train;
    motion_train::SampleConfig samples;
    std::string evaluate;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("train-motion", "Train the learned motion model (bi-LSTM) on simulated runs");
  cmd->add_option("--scenarios", opt->scenarios, "Training scenarios (never the scored ones)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--val", opt->val, "Held-out validation scenarios (early stopping)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Model file to write");
  cmd->add_option("--evaluate", opt->evaluate, "Only report an existing model's held-out error on --val")
      ->check(CLI::ExistingFile);
  cmd->add_option("--hidden", opt->train.hidden, "LSTM units per direction (the paper: 256)")->capture_default_str();
  cmd->add_option("--window", opt->samples.window, "IMU samples per input")->capture_default_str();
  cmd->add_option("--stride", opt->samples.stride_s, "One training sample every this long [s]")->capture_default_str();
  cmd->add_option("--velocity-noise", opt->samples.velocity_noise_mps,
                  "Std of the noise put on the velocity input [m/s] (the filter's velocity is that uncertain)")
      ->capture_default_str();
  cmd->add_option("--epochs", opt->train.epochs, "Most epochs")->capture_default_str();
  cmd->add_option("--patience", opt->train.patience, "Early stopping patience [epochs]")->capture_default_str();
  cmd->add_option("--seed", opt->train.seed, "Seed of initialisation and shuffling")->capture_default_str();
  cmd->add_option("--threads", opt->train.threads, "CPU threads")->capture_default_str();
  cmd->add_option("--max-minutes", opt->train.max_minutes, "Wall-clock budget")->capture_default_str();
  return [opt]() {
    motion_train::Samples tr, va;
    if (!opt->evaluate.empty()) {
      for (const auto& f : opt->val) va.append(motion_train::make_samples(sim::load_scenario(f), opt->samples));
      const LstmMotionNet net = read_lstm_model(opt->evaluate);
      opt->samples.window = net.window;
      report_heldout(net, va, opt->samples);
      return 0;
    }
    if (opt->scenarios.empty() || opt->out.empty()) throw Error("train-motion needs --scenarios and --out");
    for (const auto& f : opt->scenarios) tr.append(motion_train::make_samples(sim::load_scenario(f), opt->samples));
    for (const auto& f : opt->val) va.append(motion_train::make_samples(sim::load_scenario(f), opt->samples));
    std::printf("%zu training samples from %zu runs, %zu validation samples from %zu runs; hidden %d, window %d\n",
                tr.n, opt->scenarios.size(), va.n, opt->val.size(), opt->train.hidden, opt->samples.window);
    std::fflush(stdout);
    const auto r = motion_train::train(tr, va, opt->samples, opt->train, [](const motion_train::EpochReport& e) {
      std::printf("epoch %3d  train loss %.5f  val loss %.5f%s  %.0f s  ETA %.0f s\n", e.epoch, e.train_loss,
                  e.val_loss, e.best ? " *" : "  ", e.seconds, e.eta_s);
      std::fflush(stdout);
    });
    write_lstm_model(opt->out, r.net);
    report_heldout(r.net, va, opt->samples);
    std::printf("%s; best validation loss %.5f; %zu parameters; wrote %s\n", r.stop_reason.c_str(), r.best_val_loss,
                r.net.parameters(), opt->out.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
