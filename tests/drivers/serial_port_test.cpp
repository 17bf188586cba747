// The serial port on a pseudo-terminal pair: raw bytes both ways (no line discipline: CR,
// LF, XON/XOFF and 0x00..0xFF pass untouched), and an unplugged device (the master closed)
// reported as a SerialError, never a hang.

#include <gtest/gtest.h>

#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <vector>

#include "activeslam/drivers/serial_port.hpp"

using activeslam::drivers::SerialError;
using activeslam::drivers::SerialPort;

namespace {
struct Pty {
  int master = -1, slave = -1;
  std::string path;
  Pty() {
    char name[256];
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    path = name;
  }
  ~Pty() {
    if (master >= 0) ::close(master);
    if (slave >= 0) ::close(slave);
  }
};
}  // namespace

TEST(SerialPort, PassesEveryByteValueBothWays) {
  Pty pty;
  SerialPort port(pty.path, 115200);
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  ASSERT_EQ(::write(pty.master, all.data(), all.size()), 256);
  std::vector<std::uint8_t> got;
  std::uint8_t buf[512];
  for (int k = 0; k < 100 && got.size() < 256; ++k)
    if (port.wait_readable(50)) {
      const std::size_t n = port.read_some(buf, sizeof buf);
      got.insert(got.end(), buf, buf + n);
    }
  EXPECT_EQ(got, all);
  port.write_all(all.data(), all.size());
  std::vector<std::uint8_t> back(256);
  std::size_t n = 0;
  while (n < 256) {
    const ssize_t r = ::read(pty.master, back.data() + n, 256 - n);
    ASSERT_GT(r, 0);
    n += static_cast<std::size_t>(r);
  }
  EXPECT_EQ(back, all);
  EXPECT_FALSE(port.wait_readable(0));
}

TEST(SerialPort, AnUnpluggedDeviceIsAnErrorNotAHang) {
  Pty pty;
  SerialPort port(pty.path, 115200);
  ::close(pty.slave);
  pty.slave = -1;
  ::close(pty.master);
  pty.master = -1;
  std::uint8_t buf[16];
  EXPECT_THROW(
      {
        for (int k = 0; k < 10; ++k)
          if (port.wait_readable(100)) port.read_some(buf, sizeof buf);
      },
      SerialError);
}

TEST(SerialPort, RefusesWhatIsNoSerialDevice) {
  EXPECT_THROW(SerialPort("/nonexistent/ttyUSB9", 115200), SerialError);
  EXPECT_THROW(SerialPort("/dev/null", 115200), SerialError);  // not a terminal
  Pty pty;
  EXPECT_THROW(SerialPort(pty.path, 12345), SerialError);
}
