#include "hardware/awr_cli.hpp"

#include <chrono>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"

namespace mrio::hw {

std::string firmware_answer(const std::string& raw) {
  const std::string line(trim(raw));
  if (line.empty()) return "";
  const auto args = split_whitespace(line);
  const auto problem = check_cfg_command(line);
  if (!problem) return "Done";
  std::string answer;
  if (problem->rfind("unknown command", 0) == 0) {
    answer.append("'").append(args[0]).append("' is not recognized as a CLI command");
  } else {
    answer.append("Error: ").append(*problem);
  }
  return answer;
}

std::string send_command(SerialPort& cli, const std::string& command, int timeout_ms) {
  cli.write_all(command + "\n");
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  char buf[256];
  while (got.find(kCliPrompt) == std::string::npos) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) throw Error("no prompt from the device within " + std::to_string(timeout_ms) + " ms");
    const std::size_t n = cli.read_some(buf, sizeof buf, static_cast<int>(left.count()));
    got.append(buf, n);
  }
  // Answer: what lies between the echoed command and the prompt.
  std::string answer = got.substr(0, got.find(kCliPrompt));
  const auto echo = answer.find(command);
  if (echo != std::string::npos) answer.erase(0, echo + command.size());
  const auto first = answer.find_first_not_of("\r\n \t");
  if (first == std::string::npos) return "";
  return answer.substr(first, answer.find_last_not_of("\r\n \t") + 1 - first);
}

void upload_config(SerialPort& cli, const RadarConfig& cfg, int timeout_ms) {
  std::vector<CfgLine> lines;
  auto name_of = [](const CfgLine& l) { return std::string(split_whitespace(l.text).front()); };
  if (cfg.commands.empty() || name_of(cfg.commands.front()) != "sensorStop") lines.push_back({0, "sensorStop"});
  if (cfg.commands.size() < 2 || name_of(cfg.commands[1]) != "flushCfg") lines.push_back({0, "flushCfg"});
  lines.insert(lines.end(), cfg.commands.begin(), cfg.commands.end());
  if (cfg.commands.empty() || name_of(cfg.commands.back()) != "sensorStart") lines.push_back({0, "sensorStart"});
  for (const CfgLine& l : lines) {
    std::string answer;
    try {
      answer = send_command(cli, l.text, timeout_ms);
    } catch (const SerialError&) {
      throw;
    } catch (const Error& e) {
      throw Error(format_location(cfg.name, l.line, std::string(e.what()) + " after '" + l.text + "'"));
    }
    if (answer.find("Error") != std::string::npos || answer.find("not recognized") != std::string::npos) {
      throw Error(format_location(cfg.name, l.line, "the device rejected '" + l.text + "': " + answer));
    }
  }
}

}  // namespace mrio::hw
