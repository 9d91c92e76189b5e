// SerialLink, the I/O loop's link of the driver node and the emulator, without ROS: the host's
// end on a pseudo-terminal (opened at once, retried every reconnect period, lost when the
// device closes and opened again through a symlink), the device's end (never lost), waking,
// deadlines, and reading all there is in chunks (over a socketpair). Times are given to the
// link, not slept: every wait either has its event ready or a deadline it must not pass.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "walker_driver/serial_link.h"

namespace walker_driver {
namespace {

constexpr int kBaud = 921600;
constexpr double kPeriod = 0.5;

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A fresh directory for a symlink (the emulator's ~link), removed with it at the end.
class TempLink {
 public:
  TempLink() {
    char dir[] = "/tmp/walker_serial_link_XXXXXX";
    EXPECT_NE(mkdtemp(dir), nullptr);
    dir_ = dir;
    path_ = dir_ + "/port";
  }
  ~TempLink() {
    ::unlink(path_.c_str());
    ::rmdir(dir_.c_str());
  }
  const std::string& path() const { return path_; }

 private:
  std::string dir_;
  std::string path_;
};

// What readAll hands over, chunk by chunk.
struct Received {
  std::vector<std::size_t> chunks;
  std::string bytes;
  bool read(SerialLink& link, double now, std::string* error) {
    return link.readAll(
        now,
        [this](std::uint8_t* data, std::size_t n) {
          chunks.push_back(n);
          bytes.append(reinterpret_cast<const char*>(data), n);
        },
        error);
  }
};

// Waits (at most 2 s) until the link is readable and reads it.
std::string waitAndRead(SerialLink& link, std::string* error) {
  const double now = steadyNow();
  EXPECT_TRUE(link.wait(now, now + 2.0, 2.0).readable);
  Received got;
  EXPECT_TRUE(got.read(link, steadyNow(), error)) << *error;
  return got.bytes;
}

void writeAll(int fd, const std::string& s) {
  ASSERT_EQ(::write(fd, s.data(), s.size()), static_cast<ssize_t>(s.size()));
}

// A socketpair: this end and the other one, for chunking without a tty's buffering.
class SocketEnd : public LinkEnd {
 public:
  bool open(std::string* error) override {
    int fds[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, fds) != 0) {
      *error = "socketpair failed";
      return false;
    }
    fd_ = fds[0];
    peer_ = fds[1];
    return true;
  }
  void close() override {
    if (fd_ >= 0) ::close(fd_);
    if (peer_ >= 0) ::close(peer_);
    fd_ = peer_ = -1;
  }
  ~SocketEnd() override { close(); }
  int fd() const override { return fd_; }
  long read(std::uint8_t* buffer, std::size_t capacity, std::string*) override {
    const ssize_t n = ::read(fd_, buffer, capacity);
    return n > 0 ? static_cast<long>(n) : 0;
  }
  long write(const std::uint8_t* data, std::size_t size, std::string*) override {
    return static_cast<long>(::write(fd_, data, size));
  }
  int peer() const { return peer_; }

 private:
  int fd_ = -1;
  int peer_ = -1;
};

TEST(SerialLink, OpensAtOnceAndRetriesEveryReconnectPeriod) {
  const TempLink temp;
  const std::string& link_path = temp.path();
  SerialDeviceEnd end(link_path, kBaud);
  SerialLink link(&end, kPeriod);
  std::string error;
  EXPECT_EQ(link.openIfDue(100.0, &error), SerialLink::Opening::kFailed);  // no device yet
  EXPECT_NE(error.find(link_path), std::string::npos) << error;
  EXPECT_DOUBLE_EQ(link.nextOpenS(), 100.0 + kPeriod);
  EXPECT_FALSE(link.isOpen());

  PseudoTerminalEnd device(link_path);
  ASSERT_TRUE(device.open(&error)) << error;
  EXPECT_EQ(link.openIfDue(100.0 + kPeriod - 0.01, &error), SerialLink::Opening::kNone);
  EXPECT_FALSE(link.isOpen());
  EXPECT_EQ(link.openIfDue(100.0 + kPeriod, &error), SerialLink::Opening::kOpened) << error;
  EXPECT_TRUE(link.isOpen());
  EXPECT_EQ(link.openIfDue(200.0, &error), SerialLink::Opening::kNone);  // open: nothing to do

  writeAll(device.fd(), std::string("\x00\x01\r\n\x11\x13\x03 frame", 12));
  EXPECT_EQ(waitAndRead(link, &error), std::string("\x00\x01\r\n\x11\x13\x03 frame", 12));
}

TEST(SerialLink, ALostDeviceClosesTheLinkUntilTheReconnectPeriod) {
  const TempLink temp;
  const std::string& link_path = temp.path();
  PseudoTerminalEnd device(link_path);
  std::string error;
  ASSERT_TRUE(device.open(&error)) << error;
  SerialDeviceEnd end(link_path, kBaud);
  SerialLink link(&end, kPeriod);
  ASSERT_EQ(link.openIfDue(0.0, &error), SerialLink::Opening::kOpened) << error;

  device.close();  // the adapter unplugged: the host's end hangs up
  const double now = steadyNow();
  const SerialLink::Events events = link.wait(now, now + 2.0, 2.0);
  EXPECT_TRUE(events.readable);  // the hang-up
  Received got;
  EXPECT_FALSE(got.read(link, 50.0, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(link.isOpen());
  EXPECT_DOUBLE_EQ(link.nextOpenS(), 50.0 + kPeriod);

  ASSERT_TRUE(device.open(&error)) << error;  // a new pseudo-terminal behind the same link
  EXPECT_EQ(link.openIfDue(50.0 + kPeriod / 2, &error), SerialLink::Opening::kNone);
  ASSERT_EQ(link.openIfDue(50.0 + kPeriod, &error), SerialLink::Opening::kOpened) << error;
  writeAll(device.fd(), "again");
  EXPECT_EQ(waitAndRead(link, &error), "again");
}

TEST(SerialLink, AFailedWriteLosesTheLink) {
  PseudoTerminalEnd device;
  std::string error;
  ASSERT_TRUE(device.open(&error)) << error;
  SerialDeviceEnd end(device.slavePath(), kBaud);
  SerialLink link(&end, kPeriod);
  ASSERT_EQ(link.openIfDue(0.0, &error), SerialLink::Opening::kOpened) << error;
  const std::uint8_t frame[] = {1, 2, 3, 0};
  EXPECT_EQ(link.write(1.0, frame, sizeof(frame), &error), 4);
  device.close();
  EXPECT_EQ(link.write(2.0, frame, sizeof(frame), &error), -1);
  EXPECT_FALSE(link.isOpen());
  EXPECT_DOUBLE_EQ(link.nextOpenS(), 2.0 + kPeriod);
}

TEST(SerialLink, TheDeviceEndIsNeverLostAndReopensAfterCloseFor) {
  const TempLink temp;
  const std::string& link_path = temp.path();
  PseudoTerminalEnd device_end(link_path);
  SerialLink device(&device_end, kPeriod);
  std::string error;
  ASSERT_TRUE(device.open(0.0, &error)) << error;
  {
    SerialPort host;
    ASSERT_TRUE(host.open(link_path, kBaud, &error)) << error;
    ASSERT_EQ(host.write(reinterpret_cast<const std::uint8_t*>("cmd"), 3, &error), 3);
    EXPECT_EQ(waitAndRead(device, &error), "cmd");
  }  // the host closes its port: no hang-up on the device's side
  Received got;
  EXPECT_TRUE(got.read(device, 1.0, &error));
  EXPECT_TRUE(got.bytes.empty());
  EXPECT_TRUE(device.isOpen());

  device.closeFor(10.0, 2.0);  // the emulator's ~disconnect
  EXPECT_FALSE(device.isOpen());
  EXPECT_EQ(device.openIfDue(11.9, &error), SerialLink::Opening::kNone);
  ASSERT_EQ(device.openIfDue(12.0, &error), SerialLink::Opening::kOpened) << error;
  char target[256] = {};
  ASSERT_GT(readlink(link_path.c_str(), target, sizeof(target) - 1), 0);
  EXPECT_EQ(std::string(target), device_end.slavePath());  // the link follows the new pty
  SerialPort host;
  ASSERT_TRUE(host.open(link_path, kBaud, &error)) << error;
  ASSERT_EQ(host.write(reinterpret_cast<const std::uint8_t*>("back"), 4, &error), 4);
  EXPECT_EQ(waitAndRead(device, &error), "back");
}

TEST(SerialLink, WakeEndsTheWaitOnceAndADeadlineEndsItWithNothing) {
  SocketEnd end;
  SerialLink link(&end, kPeriod);
  std::string error;
  ASSERT_TRUE(link.canWake());
  ASSERT_TRUE(link.open(0.0, &error)) << error;

  link.wake();  // before the wait: it must not block for its 5 s
  double now = steadyNow();
  SerialLink::Events events = link.wait(now, now + 5.0, 5.0);
  EXPECT_TRUE(events.woken);
  EXPECT_FALSE(events.readable);
  EXPECT_LT(steadyNow() - now, 2.0);

  std::thread waker([&link] { link.wake(); });  // from another thread, before or during the wait
  now = steadyNow();
  events = link.wait(now, now + 5.0, 5.0);
  waker.join();
  EXPECT_TRUE(events.woken);
  EXPECT_LT(steadyNow() - now, 2.0);

  now = steadyNow();  // the wake-ups were cleared: the deadline ends this one
  events = link.wait(now, now + 0.02, 5.0);
  EXPECT_FALSE(events.woken);
  EXPECT_FALSE(events.readable);
  EXPECT_GE(steadyNow() - now, 0.015);

  now = steadyNow();  // max_wait_s bounds a far deadline
  events = link.wait(now, now + 60.0, 0.02);
  EXPECT_FALSE(events.woken);
  EXPECT_LT(steadyNow() - now, 2.0);

  writeAll(end.peer(), "x");  // watch_link false: the bytes do not end the wait
  now = steadyNow();
  events = link.wait(now, now + 0.02, 5.0, /*watch_link=*/false);
  EXPECT_FALSE(events.readable);
  EXPECT_GE(steadyNow() - now, 0.015);
  EXPECT_TRUE(link.wait(now, now + 2.0, 2.0).readable);
}

TEST(SerialLink, ReadsAllThereIsInChunksInOrder) {
  SocketEnd end;
  SerialLink link(&end, kPeriod);
  std::string error;
  ASSERT_TRUE(link.open(0.0, &error)) << error;
  std::string sent(2 * SerialLink::kReadChunk + 1808, '\0');
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = static_cast<char>(i * 7);
  writeAll(end.peer(), sent);
  Received got;
  EXPECT_TRUE(got.read(link, 0.0, &error));
  EXPECT_EQ(got.chunks,
            (std::vector<std::size_t>{SerialLink::kReadChunk, SerialLink::kReadChunk, 1808}));
  EXPECT_EQ(got.bytes, sent);
  Received nothing;  // drained: nothing more, still open
  EXPECT_TRUE(nothing.read(link, 0.0, &error));
  EXPECT_TRUE(nothing.chunks.empty());
  EXPECT_TRUE(link.isOpen());
}

}  // namespace
}  // namespace walker_driver
