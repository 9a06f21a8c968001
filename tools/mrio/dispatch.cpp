// What mrio and mrio-train-motion share: the command line kept for the records, and the dispatch from a
// parsed subcommand to its runner with milli-rio's exit codes.
#include <exception>
#include <iostream>

#include "estimator/error.hpp"
#include "tools/mrio/commands.hpp"

namespace mrio::cli {
namespace {
std::string& stored_command_line() {
  static std::string line;
  return line;
}
}  // namespace
const std::string& command_line() {
  return stored_command_line();
}
void set_command_line(int argc, char** argv) {
  std::string& line = stored_command_line();
  line.clear();
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool plain = !a.empty() && a.find_first_of(" \t'\"$\\") == std::string::npos;
    std::string quoted = "'";
    for (char ch : a) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    line += (i ? " " : "") + (plain ? a : quoted + "'");
  }
}

int run_commands(CLI::App& app, const std::map<std::string, Runner>& runners, int argc, char** argv) {
  set_command_line(argc, argv);
  if (argc < 2) {
    std::cerr << app.help();
    return 2;
  }
  // An unknown subcommand is named, with the ones that start like it (CLI11 says only "A subcommand is
  // required").
  if (const std::string first = argv[1]; !first.empty() && first[0] != '-' && !runners.count(first)) {
    std::string like, all;
    for (const auto& [name, run] : runners) {
      all += (all.empty() ? "" : ", ") + name;
      if (name.rfind(first, 0) == 0 || first.rfind(name, 0) == 0) like += (like.empty() ? "" : " or ") + name;
    }
    std::cerr << "mrio: unknown command '" << first << "'" << (like.empty() ? "" : "; did you mean " + like + "?")
              << "\ncommands: " << all << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2, as documented (not CLI11's own codes).
    return app.exit(e) == 0 ? 0 : 2;
  }
  for (CLI::App* sub : app.get_subcommands()) {
    const std::string name = sub->get_name();
    try {
      return runners.at(name)();
    } catch (const mrio::Error& e) {
      std::cerr << "mrio " << name << ": error: " << e.what() << "\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "mrio " << name << ": internal error: " << e.what() << "\n";
      return 3;
    }
  }
  return 0;
}

}  // namespace mrio::cli

