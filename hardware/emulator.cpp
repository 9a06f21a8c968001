#include "hardware/emulator.hpp"

#include "hardware/awr_cli.hpp"

namespace mrio::hw {

CliEmulator::CliEmulator(bool silent) : pty_(open_pty("AWR1843 CLI emulator")), silent_(silent) {
  thread_ = std::thread([this] { serve(); });
}

CliEmulator::~CliEmulator() {
  unplug();
}

void CliEmulator::unplug() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  pty_.master.close();
  pty_.slave_keepalive.close();
}

std::vector<std::string> CliEmulator::received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

void CliEmulator::serve() {
  std::string line;
  char buf[256];
  try {
    while (running_) {
      const std::size_t n = pty_.master.read_some(buf, sizeof buf, 20);
      for (std::size_t i = 0; i < n; ++i) {
        const char c = buf[i];
        if (c != '\n' && c != '\r') {
          line.push_back(c);
          continue;
        }
        if (line.empty()) continue;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          received_.push_back(line);
        }
        if (!silent_) {
          const std::string answer = firmware_answer(line);
          if (answer == "Done" && line.rfind("sensorStart", 0) == 0) started_ = true;
          if (answer == "Done" && line.rfind("sensorStop", 0) == 0) started_ = false;
          const std::string reply = line + "\r\n" + answer + "\r\n" + kCliPrompt;
          if (!pty_.master.write_all(reply.data(), reply.size(), &running_)) break;
        }
        line.clear();
      }
    }
  } catch (const SerialError&) {
    // The client went away: nothing more to serve.
  }
}

}  // namespace mrio::hw
