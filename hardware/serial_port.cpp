#include "hardware/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace mrio::hw {

namespace {

speed_t to_speed(int baud, const std::string& name) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: throw SerialError(name + ": unsupported baud rate " + std::to_string(baud));
  }
}

std::string sys_error(const std::string& name, const char* what) {
  return name + ": " + what + ": " + std::strerror(errno);
}

}  // namespace

SerialPort::SerialPort(const std::string& path, int baud) : name_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) throw SerialError(sys_error(path, "cannot open"));
  configure(baud);
}

SerialPort SerialPort::adopt(int fd, const std::string& name, int baud) {
  SerialPort p;
  p.fd_ = fd;
  p.name_ = name;
  p.configure(baud);
  return p;
}

void SerialPort::configure(int baud) {
  termios t{};
  if (tcgetattr(fd_, &t) != 0) {
    const std::string msg = sys_error(name_, "not a terminal");
    close();
    throw SerialError(msg);
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t s = to_speed(baud, name_);
  cfsetispeed(&t, s);
  cfsetospeed(&t, s);
  if (tcsetattr(fd_, TCSANOW, &t) != 0) {
    const std::string msg = sys_error(name_, "cannot configure");
    close();
    throw SerialError(msg);
  }
}

SerialPort::~SerialPort() {
  close();
}

SerialPort::SerialPort(SerialPort&& o) noexcept : fd_(std::exchange(o.fd_, -1)), name_(std::move(o.name_)) {}

SerialPort& SerialPort::operator=(SerialPort&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1);
    name_ = std::move(o.name_);
  }
  return *this;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::write_all(const void* data, std::size_t n, const std::atomic<bool>* keep_going) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  while (n > 0) {
    if (keep_going && !*keep_going) return false;
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN) throw SerialError(sys_error(name_, "write failed"));
      // Full (a non-blocking port): wait until it takes more, looking at keep_going every 50 ms.
      pollfd pfd{fd_, POLLOUT, 0};
      if (::poll(&pfd, 1, keep_going ? 50 : -1) < 0 && errno != EINTR)
        throw SerialError(sys_error(name_, "poll failed"));
      continue;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

std::size_t SerialPort::read_some(void* buf, std::size_t n, int timeout_ms) {
  pollfd pfd{fd_, POLLIN, 0};
  const int r = ::poll(&pfd, 1, timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return 0;
    throw SerialError(sys_error(name_, "poll failed"));
  }
  if (r == 0) return 0;
  if (pfd.revents & POLLIN) {
    const ssize_t got = ::read(fd_, buf, n);
    if (got > 0) return static_cast<std::size_t>(got);
    if (got == 0 || errno == EIO) throw SerialError(name_ + ": device disconnected");
    if (errno == EINTR || errno == EAGAIN) return 0;
    throw SerialError(sys_error(name_, "read failed"));
  }
  if (pfd.revents & (POLLHUP | POLLERR | POLLNVAL)) throw SerialError(name_ + ": device disconnected");
  return 0;
}

PtyPair open_pty(const std::string& name) {
  int master = -1, slave = -1;
  char path[256] = {};
  if (openpty(&master, &slave, path, nullptr, nullptr) != 0)
    throw SerialError(name + ": openpty failed: " + std::strerror(errno));
  // The emulator's side never blocks in write(): a client that stops reading fills the slave's queue,
  // and a blocked writer could then not be stopped (write_all with keep_going waits in steps instead).
  const int flags = fcntl(master, F_GETFL);
  if (flags < 0 || fcntl(master, F_SETFL, flags | O_NONBLOCK) != 0) {
    const std::string msg = sys_error(name, "cannot make the pty master non-blocking");
    ::close(master);
    ::close(slave);
    throw SerialError(msg);
  }
  PtyPair p;
  p.master = SerialPort::adopt(master, name, 921600);
  p.slave_keepalive = SerialPort::adopt(slave, std::string(path), 921600);
  p.slave_path = path;
  return p;
}

}  // namespace mrio::hw
