#include "walker_driver/serial_port.h"

#include <fcntl.h>
#include <linux/serial.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace walker_driver {
namespace {

struct BaudEntry {
  int baud;
  speed_t speed;
};
constexpr BaudEntry kBauds[] = {
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000},
    {3500000, B3500000}, {4000000, B4000000},
};

bool speedOf(int baud, speed_t* speed) {
  for (const auto& e : kBauds) {
    if (e.baud == baud) {
      *speed = e.speed;
      return true;
    }
  }
  return false;
}

std::string errnoText(const std::string& what) { return what + ": " + std::strerror(errno); }

bool makeRaw(int fd, speed_t speed, std::string* error) {
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    *error = errnoText("tcgetattr");
    return false;
  }
  cfmakeraw(&tio);  // no echo, no line editing, no CR/LF translation, 8 bits, no parity
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB);
  tio.c_cflag |= CLOCAL | CREAD | CS8;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0) {
    *error = errnoText("cfsetspeed");
    return false;
  }
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    *error = errnoText("tcsetattr");
    return false;
  }
  return true;
}

}  // namespace

bool isSupportedBaud(int baud) {
  speed_t s;
  return speedOf(baud, &s);
}

std::string supportedBaudList() {
  std::string s;
  for (const auto& e : kBauds) {
    s += (s.empty() ? "" : ", ") + std::to_string(e.baud);
  }
  return s;
}

bool SerialPort::open(const std::string& path, int baud, std::string* error) {
  close();
  speed_t speed;
  if (!speedOf(baud, &speed)) {
    *error = "unsupported baud rate " + std::to_string(baud) + " (use one of " +
             supportedBaudList() + ")";
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = errnoText("open " + path);
    return false;
  }
  if (!isatty(fd)) {
    *error = path + " is not a terminal (serial port or pseudo-terminal)";
    ::close(fd);
    return false;
  }
  if (!makeRaw(fd, speed, error)) {
    *error = path + ": " + *error;
    ::close(fd);
    return false;
  }
  ioctl(fd, TIOCEXCL);  // no second opener (root still can)
  serial_struct serial{};
  if (ioctl(fd, TIOCGSERIAL, &serial) == 0) {  // a real UART: no 16 ms receive batching
    serial.flags |= ASYNC_LOW_LATENCY;
    ioctl(fd, TIOCSSERIAL, &serial);
  }
  tcflush(fd, TCIOFLUSH);  // what the device sent before we were listening is old
  fd_ = fd;
  path_ = path;
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) {
    ioctl(fd_, TIOCNXCL);  // a tty another descriptor keeps open would stay exclusive
    ::close(fd_);
    fd_ = -1;
  }
}

long SerialPort::read(std::uint8_t* buffer, std::size_t capacity, std::string* error) {
  if (fd_ < 0) {
    *error = "port not open";
    return -1;
  }
  const ssize_t n = ::read(fd_, buffer, capacity);
  if (n > 0) {
    return static_cast<long>(n);
  }
  if (n == 0) {
    *error = path_ + ": end of file (the device side closed)";
    return -1;
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
    return 0;
  }
  *error = errnoText("read " + path_);
  return -1;
}

long SerialPort::write(const std::uint8_t* data, std::size_t size, std::string* error) {
  if (fd_ < 0) {
    *error = "port not open";
    return -1;
  }
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      break;  // output buffer full: the rest is dropped (a frame cut short is rejected)
    }
    *error = errnoText("write " + path_);
    return -1;
  }
  return static_cast<long>(done);
}

bool PseudoTerminal::open(std::string* error) {
  close();
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0) {
    *error = errnoText("posix_openpt");
    return false;
  }
  if (grantpt(master) != 0 || unlockpt(master) != 0) {
    *error = errnoText("grantpt/unlockpt");
    ::close(master);
    return false;
  }
  char name[128];
  if (ptsname_r(master, name, sizeof(name)) != 0) {
    *error = errnoText("ptsname_r");
    ::close(master);
    return false;
  }
  const int slave = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave < 0) {
    *error = errnoText(std::string("open ") + name);
    ::close(master);
    return false;
  }
  if (!makeRaw(slave, B921600, error)) {
    ::close(slave);
    ::close(master);
    return false;
  }
  const int flags = fcntl(master, F_GETFL);
  fcntl(master, F_SETFL, flags | O_NONBLOCK);
  master_ = master;
  slave_ = slave;
  slave_path_ = name;
  return true;
}

void PseudoTerminal::close() {
  if (slave_ >= 0) {
    ::close(slave_);
    slave_ = -1;
  }
  if (master_ >= 0) {
    ::close(master_);
    master_ = -1;
  }
  slave_path_.clear();
}

bool replaceSymlink(const std::string& target, const std::string& link, std::string* error) {
  const std::string tmp = link + ".tmp" + std::to_string(getpid());
  ::unlink(tmp.c_str());
  if (::symlink(target.c_str(), tmp.c_str()) != 0) {
    *error = errnoText("symlink " + tmp + " -> " + target);
    return false;
  }
  if (::rename(tmp.c_str(), link.c_str()) != 0) {
    *error = errnoText("rename " + tmp + " -> " + link);
    ::unlink(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace walker_driver
