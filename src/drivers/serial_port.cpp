#include "activeslam/drivers/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace activeslam::drivers {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B0;
  }
}

std::string sys(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

}  // namespace

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
  const speed_t speed = speed_of(baud);
  if (speed == B0) throw SerialError("serial " + path + ": unsupported baud rate " + std::to_string(baud));
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw SerialError(sys("cannot open", path));
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const std::string msg = sys("not a serial device:", path);
    ::close(fd_);
    throw SerialError(msg);
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const std::string msg = sys("cannot configure", path);
    ::close(fd_);
    throw SerialError(msg);
  }
  flush_input();
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::wait_readable(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return false;
    throw SerialError(sys("poll", path_));
  }
  if (r == 0) return false;
  if (p.revents & POLLIN) return true;  // read what is left before the hang-up
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) throw SerialError("device " + path_ + " hung up (unplugged?)");
  return false;
}

std::size_t SerialPort::read_some(std::uint8_t* buf, std::size_t cap) {
  const ssize_t n = ::read(fd_, buf, cap);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n == 0) throw SerialError("device " + path_ + ": end of file (unplugged?)");
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  throw SerialError(sys("read from", path_));
}

void SerialPort::write_all(const std::uint8_t* data, std::size_t size, int timeout_ms) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      throw SerialError(sys("write to", path_));
    pollfd p{fd_, POLLOUT, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r == 0) throw SerialError("write to " + path_ + ": timed out");
    if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)))
      throw SerialError("device " + path_ + " hung up (unplugged?)");
  }
}

void SerialPort::flush_input() { ::tcflush(fd_, TCIFLUSH); }

bool SerialPort::set_dtr(bool on) {
  int bit = TIOCM_DTR;
  return ::ioctl(fd_, on ? TIOCMBIS : TIOCMBIC, &bit) == 0;
}

}  // namespace activeslam::drivers
