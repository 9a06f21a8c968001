#pragma once
/// The AWR1843 (SDK 3.x out-of-box demo) command-line port: uploading a .cfg line by line, and the
/// firmware's side of the same conversation (used by the emulator).

#include <string>

#include "estimator/radar_config.hpp"
#include "hardware/serial_port.hpp"

namespace mrio::hw {

/// The demo's prompt.
inline constexpr const char* kCliPrompt = "mmwDemo:/>";

/// Sends sensorStop and flushCfg (unless the file starts with them), every command of the .cfg, and
/// sensorStart last; waits for the echo, the answer and the prompt after each line (at most
/// timeout_ms per line). Throws Error "file:line: the device rejected '<cmd>': <its words>" on
/// `Error` or `not recognized`, and "file:line: no prompt ... " on a timeout.
void upload_config(SerialPort& cli, const RadarConfig& cfg, int timeout_ms = 1000);

/// Sends one command and returns the device's answer (the text between the echo and the prompt).
std::string send_command(SerialPort& cli, const std::string& command, int timeout_ms);

/// What the firmware answers to one line (after echoing it): "Done", an error, or "not recognized".
std::string firmware_answer(const std::string& line);

}  // namespace mrio::hw
