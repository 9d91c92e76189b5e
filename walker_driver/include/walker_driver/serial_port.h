// The serial port without ROS: termios raw 8N1 at a configurable baud rate, non-blocking, for
// the driver; and a pseudo-terminal (posix_openpt) for the emulator and the tests, whose slave
// side the driver opens as if it were the robot's USB-serial adapter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace walker_driver {

// The baud rates termios supports here (B9600 .. B4000000).
bool isSupportedBaud(int baud);
std::string supportedBaudList();

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens `path` (a tty, a pty slave or a symlink to one) raw, 8N1, no flow control,
  // non-blocking, with exclusive access, and discards what was buffered before. On a real UART
  // also asks for the driver's low-latency mode (ignored where unsupported).
  bool open(const std::string& path, int baud, std::string* error);
  void close();
  bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }

  // What is there to read: > 0 bytes, 0 nothing (would block), -1 the port is gone (*error).
  long read(std::uint8_t* buffer, std::size_t capacity, std::string* error);
  // Writes; returns the bytes written (fewer when the output buffer is full), -1 on an error.
  long write(const std::uint8_t* data, std::size_t size, std::string* error);

 private:
  int fd_ = -1;
  std::string path_;
};

// A pseudo-terminal pair: the device side (master) for the emulator; the slave's path is what
// the driver opens. The slave is set raw at once and one slave descriptor is kept open, so
// that the master reads nothing but the host's bytes and sees no hang-up between two driver
// connections.
class PseudoTerminal {
 public:
  PseudoTerminal() = default;
  ~PseudoTerminal() { close(); }
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  bool open(std::string* error);
  void close();
  bool isOpen() const { return master_ >= 0; }
  int masterFd() const { return master_; }
  const std::string& slavePath() const { return slave_path_; }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

// Points `link` at `target`, replacing an existing link atomically (symlink + rename).
bool replaceSymlink(const std::string& target, const std::string& link, std::string* error);

}  // namespace walker_driver
