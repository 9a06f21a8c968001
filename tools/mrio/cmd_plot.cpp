// mrio plot: the figures of a `mrio run` folder (top view, errors over time, one association frame).
#include <cstdio>
#include <memory>

#include "tools/mrio/commands.hpp"
#include "tools/plot/figures.hpp"

namespace mrio::cli {

Runner register_plot(CLI::App& app) {
  struct Options {
    std::string dir, variant = "milli-rio";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw the figures of a mrio run folder (PNG)");
  cmd->add_option("RUN_DIR", opt->dir, "Output folder of mrio run")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--variant", opt->variant, "Variant whose map points and association frame are drawn")
      ->capture_default_str();
  return [opt]() {
    for (const auto& f : plot::write_run_figures(opt->dir, opt->variant)) std::printf("wrote %s\n", f.c_str());
    return 0;
  };
}

}  // namespace mrio::cli
