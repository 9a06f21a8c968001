// mrio config: the pipeline configuration's defaults as YAML (what --config reads), or its reference page.
#include <iostream>
#include <memory>

#include "estimator/config_schema.hpp"
#include "estimator/runner.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {

Runner register_config(CLI::App& app) {
  struct Options {
    bool markdown = false;
    std::string variant = "milli-rio";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("config", "Print the pipeline configuration (defaults of a variant) as YAML");
  cmd->add_flag("--markdown", opt->markdown, "Print the reference of every key instead (docs/pipeline-config.md)");
  cmd->add_option("--variant", opt->variant, "The variant whose defaults to print")->capture_default_str();
  return [opt]() {
    if (opt->markdown) {
      std::cout << pipeline_config_markdown();
    } else {
      std::cout << pipeline_config_yaml(variant_config(opt->variant));
    }
    return 0;
  };
}

}  // namespace mrio::cli
