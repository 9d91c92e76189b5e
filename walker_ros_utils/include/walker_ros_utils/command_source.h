// One source of hip torque commands. The simulator and the driver obey the HipTorque messages
// of one publisher (by default the controller, walker_control) and reject and count the rest;
// a second publisher on the command topic is reported. The publisher is known by the caller id
// of its connection (ros::MessageEvent::getPublisherName()); inside a nodelet manager an
// intra-process message carries the manager's own name. ROS 1 cannot authenticate: a caller id
// is what the publisher says it is, so this guards against a second, mistaken publisher (a
// rostopic pub, a second controller), not against an attacker who reaches the ROS network
// (README, "Network").
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace walker_ros_utils {

// Not thread-safe: a node that calls accept() and reads the counters from different threads
// guards the gate with a mutex of its own.
class CommandSourceGate {
 public:
  // allowed: the caller ids obeyed; empty: every publisher (the behaviour before the gate).
  explicit CommandSourceGate(std::vector<std::string> allowed = {})
      : allowed_(std::move(allowed)) {}

  // True when a command from this caller id is to be obeyed; false counts it as foreign.
  bool accept(const std::string& caller_id) {
    if (allowed_.empty()) return true;
    for (const auto& a : allowed_)
      if (a == caller_id) return true;
    ++rejected_;
    last_foreign_ = caller_id;
    return false;
  }

  const std::vector<std::string>& allowed() const { return allowed_; }
  std::string allowedText() const {
    if (allowed_.empty()) return "any publisher";
    std::string s;
    for (const auto& a : allowed_) s += (s.empty() ? "" : ", ") + a;
    return s;
  }
  std::uint64_t rejected() const { return rejected_; }
  const std::string& lastForeignSource() const { return last_foreign_; }

 private:
  std::vector<std::string> allowed_;
  std::uint64_t rejected_ = 0;
  std::string last_foreign_;
};

}  // namespace walker_ros_utils
