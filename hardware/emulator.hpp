#pragma once
/// A device emulator for the AWR1843 out-of-box demo's CLI port on a pseudo-terminal: it echoes every
/// line, answers as the firmware does (Done / Error / not recognized) and prints the prompt, and records
/// the configuration it was sent. (Streaming TLV frames and the IMU's port are issue 6's next steps.)

#include <atomic>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hardware/serial_port.hpp"

namespace mrio::hw {

class CliEmulator {
 public:
  /// silent: never answer (to test timeouts).
  explicit CliEmulator(bool silent = false);
  ~CliEmulator();
  CliEmulator(const CliEmulator&) = delete;
  CliEmulator& operator=(const CliEmulator&) = delete;

  /// The device path a client opens (like /dev/ttyACM0).
  const std::string& cli_path() const { return pty_.slave_path; }
  /// Lines received so far, in order.
  std::vector<std::string> received() const;
  bool sensor_started() const { return started_; }
  /// Stops answering and closes the port (the client then sees a disconnect).
  void unplug();

 private:
  void serve();
  PtyPair pty_;
  bool silent_;
  std::atomic<bool> running_{true};
  std::atomic<bool> started_{false};
  mutable std::mutex mutex_;
  std::vector<std::string> received_;
  std::thread thread_;
};

}  // namespace mrio::hw
