#include "walker_driver/serial_link.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>

namespace walker_driver {

bool PseudoTerminalEnd::open(std::string* error) {
  if (!pty_.open(error)) {
    return false;
  }
  if (!link_.empty() && !replaceSymlink(pty_.slavePath(), link_, error)) {
    pty_.close();
    return false;
  }
  return true;
}

long PseudoTerminalEnd::read(std::uint8_t* buffer, std::size_t capacity, std::string*) {
  const ssize_t n = ::read(pty_.masterFd(), buffer, capacity);
  return n > 0 ? static_cast<long>(n) : 0;
}

long PseudoTerminalEnd::write(const std::uint8_t* data, std::size_t size, std::string*) {
  const ssize_t n = ::write(pty_.masterFd(), data, size);
  return n > 0 ? static_cast<long>(n) : 0;
}

SerialLink::SerialLink(LinkEnd* end, double reconnect_period_s)
    : end_(end),
      reconnect_period_s_(reconnect_period_s),
      wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
      rx_(kReadChunk) {}

SerialLink::~SerialLink() {
  if (wake_fd_ >= 0) {
    ::close(wake_fd_);
  }
}

bool SerialLink::open(double now_s, std::string* error) {
  if (end_->open(error)) {
    return true;
  }
  next_open_s_ = now_s + reconnect_period_s_;
  return false;
}

SerialLink::Opening SerialLink::openIfDue(double now_s, std::string* error) {
  if (isOpen() || now_s < next_open_s_) {
    return Opening::kNone;
  }
  return open(now_s, error) ? Opening::kOpened : Opening::kFailed;
}

void SerialLink::closeFor(double now_s, double duration_s) {
  end_->close();
  next_open_s_ = now_s + duration_s;
}

SerialLink::Events SerialLink::wait(double now_s, double until_s, double max_wait_s,
                                    bool watch_link) {
  const double wait_s = std::clamp(until_s - now_s, 0.0, max_wait_s);
  timespec ts;
  ts.tv_sec = static_cast<time_t>(wait_s);
  ts.tv_nsec = static_cast<long>((wait_s - static_cast<double>(ts.tv_sec)) * 1e9);
  const int link_fd = watch_link ? end_->fd() : -1;
  pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {link_fd, POLLIN, 0}};
  ppoll(fds, 2, &ts, nullptr);  // a negative descriptor is not watched
  Events events;
  if (fds[0].revents & POLLIN) {
    std::uint64_t count;
    (void)!::read(wake_fd_, &count, sizeof(count));
    events.woken = true;
  }
  events.readable = link_fd >= 0 && (fds[1].revents & (POLLIN | POLLHUP | POLLERR | POLLNVAL));
  return events;
}

void SerialLink::wake() {
  const std::uint64_t one = 1;
  if (wake_fd_ >= 0) {
    (void)!::write(wake_fd_, &one, sizeof(one));
  }
}

long SerialLink::write(double now_s, const std::uint8_t* data, std::size_t size,
                       std::string* error) {
  const long n = end_->write(data, size, error);
  if (n < 0) {
    closeFor(now_s, reconnect_period_s_);
  }
  return n;
}

}  // namespace walker_driver
