// The I/O loop's side of a serial link, without ROS, shared by the driver node (the host's port)
// and the emulator (the device's pseudo-terminal): wait for bytes, a wake-up or a deadline
// (ppoll); read all there is; open a closed or lost link again on a schedule.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "walker_driver/serial_port.h"

namespace walker_driver {

// One end of a byte link that can be opened again.
class LinkEnd {
 public:
  virtual ~LinkEnd() = default;
  virtual bool open(std::string* error) = 0;
  virtual void close() = 0;
  virtual int fd() const = 0;  // -1 while closed
  // > 0 bytes, 0 nothing to read now, -1 the link is gone (*error).
  virtual long read(std::uint8_t* buffer, std::size_t capacity, std::string* error) = 0;
  // The bytes written (fewer when the output buffer is full), -1 the link is gone (*error).
  virtual long write(const std::uint8_t* data, std::size_t size, std::string* error) = 0;
};

// The host's end: a serial device, a pty slave or a symlink to one (SerialPort, raw 8N1).
class SerialDeviceEnd : public LinkEnd {
 public:
  SerialDeviceEnd(std::string path, int baud) : path_(std::move(path)), baud_(baud) {}
  bool open(std::string* error) override { return port_.open(path_, baud_, error); }
  void close() override { port_.close(); }
  int fd() const override { return port_.fd(); }
  long read(std::uint8_t* buffer, std::size_t capacity, std::string* error) override {
    return port_.read(buffer, capacity, error);
  }
  long write(const std::uint8_t* data, std::size_t size, std::string* error) override {
    return port_.write(data, size, error);
  }

 private:
  std::string path_;
  int baud_;
  SerialPort port_;
};

// The device's end: a new pseudo-terminal at each opening (this end is its master), its slave
// behind `link` when one is given. It never reports the link gone: PseudoTerminal keeps a slave
// descriptor open, so the master sees no hang-up when the host closes; a read that fails is
// nothing to read, a write that fails wrote nothing.
class PseudoTerminalEnd : public LinkEnd {
 public:
  explicit PseudoTerminalEnd(std::string link = "") : link_(std::move(link)) {}
  bool open(std::string* error) override;
  void close() override { pty_.close(); }
  int fd() const override { return pty_.masterFd(); }
  long read(std::uint8_t* buffer, std::size_t capacity, std::string* error) override;
  long write(const std::uint8_t* data, std::size_t size, std::string* error) override;
  const std::string& slavePath() const { return pty_.slavePath(); }
  const std::string& link() const { return link_; }

 private:
  std::string link_;
  PseudoTerminal pty_;
};

class SerialLink {
 public:
  static constexpr std::size_t kReadChunk = 4096;

  enum class Opening { kNone, kOpened, kFailed };
  struct Events {
    bool readable = false;  // bytes, or a hang-up or an error to read
    bool woken = false;     // wake() was called
  };

  // end: not owned, outlives this. A closed link is opened at the first openIfDue(), and again
  // reconnect_period_s after a failed try or a loss.
  SerialLink(LinkEnd* end, double reconnect_period_s);
  ~SerialLink();
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;

  bool canWake() const { return wake_fd_ >= 0; }  // the eventfd was made
  bool isOpen() const { return end_->fd() >= 0; }
  double nextOpenS() const { return next_open_s_; }
  LinkEnd& end() { return *end_; }

  // Tries to open now; on failure (*error) the next try is due reconnect_period_s later.
  bool open(double now_s, std::string* error);
  // kOpened: opened now; kFailed: the try that was due failed (*error); kNone: open or not due.
  Opening openIfDue(double now_s, std::string* error);
  void close() { end_->close(); }
  // Closes the link; the next opening is due at now_s + duration_s.
  void closeFor(double now_s, double duration_s);

  // Waits (ppoll) until the link is readable (when watch_link and open), wake() is called, or
  // until_s, at most max_wait_s. Clears the wake-up.
  Events wait(double now_s, double until_s, double max_wait_s, bool watch_link = true);
  // Any thread: ends the current or the next wait().
  void wake();

  // Reads all there is in chunks of kReadChunk, each handed to on_bytes(std::uint8_t*, size_t)
  // (which may change the bytes). False: the link is lost (*error), closed, and its next opening
  // due reconnect_period_s after now_s.
  template <typename OnBytes>
  bool readAll(double now_s, OnBytes&& on_bytes, std::string* error) {
    for (;;) {
      const long n = end_->read(rx_.data(), rx_.size(), error);
      if (n < 0) {
        closeFor(now_s, reconnect_period_s_);
        return false;
      }
      if (n == 0) {
        return true;
      }
      on_bytes(rx_.data(), static_cast<std::size_t>(n));
      if (static_cast<std::size_t>(n) < rx_.size()) {
        return true;
      }
    }
  }
  // As LinkEnd::write; -1: the link is lost (*error) and closed as by readAll.
  long write(double now_s, const std::uint8_t* data, std::size_t size, std::string* error);

 private:
  LinkEnd* end_;
  double reconnect_period_s_;
  double next_open_s_ = 0.0;
  int wake_fd_ = -1;
  std::vector<std::uint8_t> rx_;
};

}  // namespace walker_driver
