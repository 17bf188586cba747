#pragma once
// A serial device (or pseudo-terminal) in raw mode: 8N1, no flow control, no line
// discipline, non-blocking, waited on with poll(2). Failures throw SerialError naming the
// device and the system's reason; an unplugged device (hang-up, EIO, end of file) is one.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace activeslam::drivers {

class SerialError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SerialPort {
 public:
  /// Opens `path` at `baud` (one of the standard rates, 9600..921600). Throws SerialError.
  SerialPort(const std::string& path, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  const std::string& path() const { return path_; }
  int fd() const { return fd_; }

  /// Waits up to timeout_ms for bytes; true when some can be read. Throws on hang-up.
  bool wait_readable(int timeout_ms);
  /// Reads what is there, up to `cap` bytes, without waiting (0: nothing yet). Throws on
  /// hang-up or a read error.
  std::size_t read_some(std::uint8_t* buf, std::size_t cap);
  /// Writes all of it, waiting up to timeout_ms for room. Throws on failure.
  void write_all(const std::uint8_t* data, std::size_t size, int timeout_ms = 100);
  /// Discards what was received and not read.
  void flush_input();
  /// Sets or clears DTR, which switches the motor of an RPLIDAR on its USB adapter; false
  /// where the device has no modem lines (a pseudo-terminal).
  bool set_dtr(bool on);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace activeslam::drivers
