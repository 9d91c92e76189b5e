// SerialPort (termios, raw) against a PseudoTerminal: bytes both ways unchanged (no echo, no
// CR/LF translation), a hang-up when the device side closes, reopening through a symlink.
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

#include "walker_driver/serial_port.h"

namespace walker_driver {
namespace {

// Reads from fd until n bytes arrived or 2 s passed.
std::vector<std::uint8_t> readSome(int fd, std::size_t n) {
  std::vector<std::uint8_t> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (got.size() < n && std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) > 0 && (p.revents & POLLIN)) {
      std::uint8_t buf[256];
      const ssize_t k = ::read(fd, buf, sizeof(buf));
      if (k > 0) got.insert(got.end(), buf, buf + k);
    }
  }
  return got;
}

TEST(SerialPort, RejectsUnsupportedBaudAndMissingPort) {
  SerialPort port;
  std::string error;
  EXPECT_FALSE(port.open("/dev/null", 12345, &error));
  EXPECT_NE(error.find("921600"), std::string::npos) << error;
  EXPECT_FALSE(port.open("/nonexistent/tty", 921600, &error));
  EXPECT_FALSE(port.open("/dev/null", 921600, &error));  // not a terminal
  EXPECT_TRUE(isSupportedBaud(921600));
  EXPECT_TRUE(isSupportedBaud(115200));
}

TEST(SerialPort, RawBytesBothWaysOverAPseudoTerminal) {
  PseudoTerminal pty;
  std::string error;
  ASSERT_TRUE(pty.open(&error)) << error;
  SerialPort port;
  ASSERT_TRUE(port.open(pty.slavePath(), 921600, &error)) << error;
  // Every byte value, including 0x00, CR, LF, XON/XOFF and ^C, passes unchanged.
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);
  ASSERT_EQ(::write(pty.masterFd(), all.data(), all.size()), 256);
  std::vector<std::uint8_t> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (got.size() < 256 && std::chrono::steady_clock::now() < deadline) {
    pollfd p{port.fd(), POLLIN, 0};
    poll(&p, 1, 100);
    std::uint8_t buf[512];
    const long n = port.read(buf, sizeof(buf), &error);
    ASSERT_GE(n, 0) << error;
    got.insert(got.end(), buf, buf + n);
  }
  EXPECT_EQ(got, all);
  ASSERT_EQ(port.write(all.data(), all.size(), &error), 256) << error;
  EXPECT_EQ(readSome(pty.masterFd(), 256), all);  // no echo of what the master wrote
}

TEST(SerialPort, DeviceSideClosingIsReportedAndTheLinkCanBeReopened) {
  const std::string link = "/tmp/walker_driver_test_pty_" + std::to_string(getpid());
  PseudoTerminal pty;
  std::string error;
  ASSERT_TRUE(pty.open(&error)) << error;
  ASSERT_TRUE(replaceSymlink(pty.slavePath(), link, &error)) << error;
  SerialPort port;
  ASSERT_TRUE(port.open(link, 921600, &error)) << error;
  pty.close();
  pollfd p{port.fd(), POLLIN, 0};
  ASSERT_EQ(poll(&p, 1, 2000), 1);
  EXPECT_TRUE(p.revents & (POLLHUP | POLLERR | POLLIN));
  std::uint8_t buf[16];
  EXPECT_EQ(port.read(buf, sizeof(buf), &error), -1);
  port.close();
  // The device comes back on a new pseudo-terminal; the same link finds it.
  PseudoTerminal again;
  ASSERT_TRUE(again.open(&error)) << error;
  ASSERT_TRUE(replaceSymlink(again.slavePath(), link, &error)) << error;
  ASSERT_TRUE(port.open(link, 921600, &error)) << error;
  const std::uint8_t hello[] = {1, 2, 0, 3};
  EXPECT_EQ(port.write(hello, sizeof(hello), &error), 4);
  EXPECT_EQ(readSome(again.masterFd(), 4), std::vector<std::uint8_t>(hello, hello + 4));
  ::unlink(link.c_str());
}

}  // namespace
}  // namespace walker_driver
