#include "serial_port.hpp"

#include <humanpt/errors.hpp>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

namespace humanpt::alter {

unsigned baud_constant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return 0;
  }
}

void SerialPort::open(const std::string& device, int baud) {
  close();
  device_ = device, baud_ = baud;
  const std::string where = device + " at " + std::to_string(baud) + " baud";
  const unsigned speed = baud_constant(baud);
  if (!speed) throw InputError(where + ": unsupported baud (expected 9600, 19200, 38400, 57600, 115200 or 230400)");
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw InputError(where + ": cannot open: " + std::strerror(errno));
  termios t{};
  if (tcgetattr(fd_, &t) != 0) {
    const std::string why = std::strerror(errno);
    close();
    throw InputError(where + ": not a serial line (tcgetattr: " + why + ")");
  }
  cfmakeraw(&t);  // no echo, no line discipline, 8 bits
  t.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_cc[VMIN] = 0, t.c_cc[VTIME] = 0;  // deadlines come from poll, not from termios
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd_, TCSANOW, &t) != 0) {
    const std::string why = std::strerror(errno);
    close();
    throw InputError(where + ": cannot set raw 8N1 (tcsetattr: " + why + ")");
  }
  tcflush(fd_, TCIOFLUSH);
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::write_all(const std::uint8_t* data, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) { done += static_cast<std::size_t>(w); continue; }
    if (w < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 100) <= 0) return error_ = device_ + ": write timed out", false;
      continue;
    }
    error_ = device_ + ": write failed: " + std::strerror(errno);
    return false;
  }
  return true;
}

long SerialPort::read_some(std::uint8_t* data, std::size_t capacity, int timeout_ms) {
  if (fd_ < 0) return error_ = device_ + ": not open", -1;
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR ? 0 : (error_ = device_ + ": poll failed: " + std::strerror(errno), -1);
  if (r == 0) return 0;
  const ssize_t n = ::read(fd_, data, capacity);
  if (n > 0) return n;
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  // A pty slave reads EIO once the master is closed: the controller is unplugged.
  error_ = device_ + ": line closed (" + (n == 0 ? std::string("end of file") : std::strerror(errno)) + ")";
  return -1;
}

}  // namespace humanpt::alter
