// The hardware-in-the-loop tests' observer and fixture (hil_test.cpp, hil_test_commands.cpp): the
// system under test, what the tests observe of it and how they wait for it.
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <sys/wait.h>
#include <unistd.h>
#include <walker_control/joint_names.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_msgs/HipTorque.h>
#include <walker_msgs/WalkerState.h>
#include <walker_ros_utils/param_table_checks.h>
#include <walker_sim/ros/gait_event.h>
#include <xmlrpcpp/XmlRpc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace walker_driver_hil {

inline double wallNow() { return ros::WallTime::now().toSec(); }

// A GaitEvent type that stops the walker until reset: the core's failure set.
using walker_sim::isFailure;

// Everything the tests observe, guarded by one mutex; waitFor() re-checks its predicate on every
// message and at least every 10 ms.
class Observer {
 public:
  Observer() {
    ros::NodeHandle nh;
    const ros::TransportHints fast = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh.subscribe("/diagnostics", 100, &Observer::onDiagnostics, this));
    subs_.push_back(nh.subscribe("/walker_emulator/gait_event", 100, &Observer::onEvent, this));
    subs_.push_back(
        nh.subscribe("/walker_emulator/ground_truth", 5000, &Observer::onTruth, this, fast));
    subs_.push_back(nh.subscribe("joint_states", 5000, &Observer::onJoints, this, fast));
    if (ros::param::param("~observe_commands", false)) {
      subs_.push_back(nh.subscribe("walker/hip_torque", 5000, &Observer::onCommand, this, fast));
    }
  }

  template <typename Pred>
  bool waitFor(double timeout_s, Pred pred) {
    const double deadline = wallNow() + timeout_s;
    std::unique_lock<std::mutex> lock(m);
    while (!pred()) {
      if (wallNow() >= deadline || !ros::ok()) {
        return false;
      }
      cv.wait_for(lock, std::chrono::milliseconds(10));
    }
    return true;
  }

  // The driver's diagnostics: status `task` ("safety" or "link") of node `node`. Call locked.
  const diagnostic_msgs::DiagnosticStatus* status(const std::string& node,
                                                  const std::string& task) {
    const auto it = diag.find(node + ": " + task);
    return it == diag.end() ? nullptr : &it->second;
  }
  std::string value(const std::string& node, const std::string& task, const std::string& key) {
    const diagnostic_msgs::DiagnosticStatus* s = status(node, task);
    if (s == nullptr) return "";
    for (const auto& kv : s->values) {
      if (kv.key == key) return kv.value;
    }
    return "";
  }
  double number(const std::string& node, const std::string& task, const std::string& key) {
    const std::string v = value(node, task, key);
    return v.empty() ? std::nan("") : std::stod(v);
  }
  bool messageHas(const std::string& node, const std::string& task, const std::string& text) {
    const diagnostic_msgs::DiagnosticStatus* s = status(node, task);
    return s != nullptr && s->message.find(text) != std::string::npos;
  }
  std::string describe(const std::string& node, const std::string& task) {
    const diagnostic_msgs::DiagnosticStatus* s = status(node, task);
    return s == nullptr ? "(no status)" : "[" + std::to_string(s->level) + "] " + s->message;
  }

  std::mutex m;
  std::condition_variable cv;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diag;
  std::map<std::string, int> diag_updates;
  int heel_strikes = 0;
  int failures = 0;
  std::string failure;
  std::vector<walker_msgs::GaitEvent> steps;
  std::uint64_t joint_states = 0;
  double last_joint_state_s = 0.0;
  double last_hip_position = 0.0;
  std::vector<std::string> last_joint_names;
  std::uint64_t truths = 0;
  walker_msgs::WalkerState last_truth;
  std::uint64_t commands = 0;
  double last_command_s = 0.0;
  double last_command_nm = 0.0;
  std::function<void(const walker_msgs::HipTorque&, double)> on_command;  // called locked
  std::function<void(const walker_msgs::WalkerState&)> on_truth;          // called locked

 private:
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& s : msg->status) {
      diag[s.name] = s;
      ++diag_updates[s.name];
    }
    cv.notify_all();
  }
  void onEvent(const walker_msgs::GaitEvent::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(m);
    if (msg->type == walker_msgs::GaitEvent::HEEL_STRIKE) {
      ++heel_strikes;
      steps.push_back(*msg);
    } else if (isFailure(msg->type)) {
      ++failures;
      failure = msg->description;
    }
    cv.notify_all();
  }
  void onTruth(const walker_msgs::WalkerState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(m);
    ++truths;
    last_truth = *msg;
    if (on_truth) on_truth(*msg);
    cv.notify_all();
  }
  void onJoints(const sensor_msgs::JointState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(m);
    ++joint_states;
    last_joint_state_s = wallNow();
    if (!msg->position.empty()) last_hip_position = msg->position[0];
    last_joint_names = msg->name;
    cv.notify_all();
  }
  void onCommand(const walker_msgs::HipTorque::ConstPtr& msg) {
    const double now = ros::Time::now().toSec();
    std::lock_guard<std::mutex> lock(m);
    ++commands;
    last_command_s = now;
    last_command_nm = msg->torque_nm;
    if (on_command) on_command(*msg, now);
    cv.notify_all();
  }

  std::vector<ros::Subscriber> subs_;
};

// Runs f when the scope ends, also on an ASSERT's early return (callbacks that capture a test's
// locals, a thread to join).
class ScopeExit {
 public:
  explicit ScopeExit(std::function<void()> f) : f_(std::move(f)) {}
  ~ScopeExit() { f_(); }
  ScopeExit(const ScopeExit&) = delete;
  ScopeExit& operator=(const ScopeExit&) = delete;

 private:
  std::function<void()> f_;
};

constexpr const char* kDriver = "walker_driver";
constexpr const char* kEmulator = "walker_emulator";

class Hil : public ::testing::Test {
 protected:
  void SetUp() override {
    spinner_.start();
    // The driver is up, connected and (with auto_enable) enabled.
    ASSERT_TRUE(obs_.waitFor(30.0, [this] { return obs_.status(kDriver, "safety") != nullptr; }))
        << "no diagnostics from the driver";
  }
  void TearDown() override { spinner_.stop(); }

  void waitEnabled(double timeout_s = 20.0) {
    ASSERT_TRUE(
        obs_.waitFor(timeout_s, [this] { return obs_.messageHas(kDriver, "safety", "enabled"); }))
        << "driver: " << obs_.describe(kDriver, "safety");
  }

  // Walks `steps` heel strikes (counted from now) without a failure.
  void walk(int steps, double timeout_s) {
    int start;
    {
      std::lock_guard<std::mutex> lock(obs_.m);
      start = obs_.heel_strikes;
    }
    const bool done = obs_.waitFor(
        timeout_s, [&] { return obs_.heel_strikes - start >= steps || obs_.failures > 0; });
    std::lock_guard<std::mutex> lock(obs_.m);
    ASSERT_EQ(obs_.failures, 0) << "the walker failed: " << obs_.failure << " after "
                                << obs_.heel_strikes - start << " heel strikes";
    ASSERT_TRUE(done) << "only " << obs_.heel_strikes - start << " heel strikes in " << timeout_s
                      << " s";
  }

  bool call(const std::string& name, std::string* message = nullptr) {
    std_srvs::Trigger srv;
    if (!ros::service::waitForService(name, ros::Duration(10.0)) ||
        !ros::service::call(name, srv)) {
      ADD_FAILURE() << "service " << name << " unavailable";
      return false;
    }
    if (message) *message = srv.response.message;
    return srv.response.success;
  }
  bool setBool(const std::string& name, bool value) {
    std_srvs::SetBool srv;
    srv.request.data = value;
    return ros::service::waitForService(name, ros::Duration(10.0)) &&
           ros::service::call(name, srv) && srv.response.success;
  }

  // Reports the walk's mean step (the test's result XML and the log).
  void reportSteps() {
    std::lock_guard<std::mutex> lock(obs_.m);
    if (obs_.steps.size() < 4) return;
    double length = 0.0, duration = 0.0;
    std::size_t n = 0;
    for (std::size_t i = obs_.steps.size() / 2; i < obs_.steps.size(); ++i, ++n) {
      length += obs_.steps[i].step_length_m;
      duration += obs_.steps[i].step_duration_s;
    }
    length /= n;
    duration /= n;
    RecordProperty("heel_strikes", obs_.heel_strikes);
    RecordProperty("mean_step_length_mm", static_cast<int>(std::lround(length * 1000)));
    RecordProperty("mean_step_duration_ms", static_cast<int>(std::lround(duration * 1000)));
    ROS_INFO("hil: %d heel strikes; the later half: step %.3f m, %.3f s, %.3f m/s",
             obs_.heel_strikes, length, duration, length / duration);
  }

  ros::AsyncSpinner spinner_{4};
  Observer obs_;
};
}  // namespace walker_driver_hil
