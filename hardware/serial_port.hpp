#pragma once
/// A serial port over termios: raw mode, standard baud rates up to 921600, reads with timeouts, clean
/// errors on open, read and write failures and on disconnect. Also opens pseudo-terminal pairs (the
/// device emulator serves the chip's ports on those).

#include <atomic>
#include <cstdint>
#include <string>

#include "estimator/error.hpp"

namespace mrio::hw {

/// A failure of a serial device: the message names the device and the system's reason.
class SerialError : public Error {
 public:
  using Error::Error;
};

class SerialPort {
 public:
  SerialPort() = default;
  /// Opens `path` in raw 8N1 mode at `baud` (9600 ... 921600); throws SerialError.
  SerialPort(const std::string& path, int baud);
  /// Takes ownership of an open file descriptor (e.g. one end of a pty pair), configured raw.
  static SerialPort adopt(int fd, const std::string& name, int baud);
  ~SerialPort();
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  bool is_open() const { return fd_ >= 0; }
  const std::string& name() const { return name_; }
  int fd() const { return fd_; }

  /// Writes everything, waiting while the port cannot take more; throws SerialError on failure or
  /// disconnect.
  void write_all(const void* data, std::size_t n) { write_all(data, n, nullptr); }
  void write_all(const std::string& s) { write_all(s.data(), s.size(), nullptr); }
  /// As above, but gives up (returns false, the rest unwritten) once `keep_going` turns false: a writer
  /// whose reader went away (a pty slave nobody reads fills up and then takes nothing) can still be
  /// stopped. Returns true when everything was written.
  bool write_all(const void* data, std::size_t n, const std::atomic<bool>* keep_going);
  /// Reads up to n bytes, waiting at most timeout_ms for the first; returns 0 on timeout; throws
  /// SerialError on failure or when the other end went away.
  std::size_t read_some(void* buf, std::size_t n, int timeout_ms);
  void close();

 private:
  void configure(int baud);
  int fd_ = -1;
  std::string name_;
};

/// A pseudo-terminal pair (raw): the emulator owns the master; a client opens slave_path as a serial port.
/// The slave stays open here so the master does not see EIO before a client connects.
struct PtyPair {
  SerialPort master;
  std::string slave_path;
  SerialPort slave_keepalive;
};
PtyPair open_pty(const std::string& name);

}  // namespace mrio::hw
