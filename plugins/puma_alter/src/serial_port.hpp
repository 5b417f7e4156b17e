#pragma once
// A serial line through termios: raw 8N1 at a chosen baud, reads with explicit deadlines (poll).
#include <cstddef>
#include <cstdint>
#include <string>

namespace humanpt::alter {

class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort() { close(); }

  /// Opens `device` raw, 8N1, no flow control. @throws InputError naming the device, the baud and why.
  void open(const std::string& device, int baud);
  void close();
  bool is_open() const { return fd_ >= 0; }
  /// Writes all bytes. @return false (and error() says why) when the line is gone.
  bool write_all(const std::uint8_t* data, std::size_t n);
  /// Waits up to timeout_ms for bytes and reads what is there. @return bytes read, 0 on timeout,
  /// -1 when the line is closed or failed (error() says why).
  long read_some(std::uint8_t* data, std::size_t capacity, int timeout_ms);
  const std::string& error() const { return error_; }
  const std::string& device() const { return device_; }

 private:
  int fd_ = -1;
  std::string device_, error_;
  int baud_ = 0;
};

/// termios speed constant for a baud rate, or 0 when termios has none.
unsigned baud_constant(int baud);

}  // namespace humanpt::alter
