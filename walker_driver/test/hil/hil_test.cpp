// walker_driver_hil_test: the test node of the hardware-in-the-loop rostests (test/hil/*.test,
// one .test per behaviour, each picking its case with --gtest_filter and carrying its own time
// limit). The system under test is launch/hardware.launch emulated:=true: the emulator
// on a pseudo-terminal, the driver, and the unchanged controller. The test observes the
// emulator's ground truth (~ground_truth, ~gait_event: the device's view, which the driver never
// uses), /joint_states, walker/hip_torque and /diagnostics, and calls the services. Every wait
// is on a condition with a deadline; nothing sleeps to synchronise.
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
#include <walker_msgs/GaitEvent.h>
#include <walker_msgs/HipTorque.h>
#include <walker_msgs/WalkerState.h>
#include <walker_ros_utils/param_table_checks.h>
#include <xmlrpcpp/XmlRpc.h>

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

#include "../../src/ros/driver_params.h"
#include "../../src/ros/emulator_params.h"

namespace {

double wallNow() { return ros::WallTime::now().toSec(); }

bool isFailure(int type) {
  using E = walker_msgs::GaitEvent;
  return type == E::SCUFF || type == E::FALL_FORWARD || type == E::FALL_BACKWARD ||
         type == E::FOOT_DID_NOT_LIFT || type == E::STEP_TIMEOUT;
}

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

const char* kDriver = "walker_driver";
const char* kEmulator = "walker_emulator";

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

// emulator + driver + the unchanged controller walk >= 20 steps of the uniform model.
TEST_F(Hil, Walk) {
  waitEnabled();
  const double start = wallNow();
  std::uint64_t joint_states0;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    joint_states0 = obs_.joint_states;
  }
  walk(20, 100.0);
  reportSteps();
  // The ground truth agrees: its step index counts the heel strikes since the release.
  EXPECT_TRUE(obs_.waitFor(1.0, [this] { return obs_.last_truth.step_index >= 20u; }))
      << obs_.last_truth.step_index;
  std::lock_guard<std::mutex> lock(obs_.m);
  const double rate = (obs_.joint_states - joint_states0) / (wallNow() - start);
  RecordProperty("joint_state_rate_hz", static_cast<int>(std::lround(rate)));
  EXPECT_TRUE(obs_.messageHas(kDriver, "link", "link OK")) << obs_.describe(kDriver, "link");
  EXPECT_EQ(obs_.number(kDriver, "link", "crc errors"), 0.0);
  EXPECT_GT(obs_.number(kDriver, "link", "state rate (Hz)"), 990.0);  // on the device's clock
  // /joint_states at the device's 1 kHz, as this node receives it (less on a busy machine).
  EXPECT_GT(rate, 500.0);
  // Controller answers later than the command timeout happen on a loaded machine; reported.
  const double timeouts = obs_.number(kDriver, "safety", "command timeouts");
  RecordProperty("command_timeouts", static_cast<int>(timeouts));
  ROS_INFO("hil: /joint_states at %.0f Hz here; %.0f command timeouts", rate, timeouts);
}

// The same with 1 % of the bytes corrupted (both directions): frames are dropped and counted,
// the walk goes on.
TEST_F(Hil, CorruptBytes) {
  waitEnabled();
  walk(20, 100.0);
  reportSteps();
  // The diagnostics period is 1 s: the counters of the latest report.
  std::lock_guard<std::mutex> lock(obs_.m);
  const double crc = obs_.number(kDriver, "link", "crc errors");
  const double cobs = obs_.number(kDriver, "link", "cobs errors");
  const double oversized = obs_.number(kDriver, "link", "oversized");
  const double dropped = obs_.number(kDriver, "link", "dropped frames (sequence gaps)");
  const double frames_ok = obs_.number(kDriver, "link", "frames ok");
  const double device_rx = obs_.number(kDriver, "link", "device rx errors");
  const double injected = obs_.number(kEmulator, "device", "bytes corrupted (injected)");
  const double from_host = obs_.number(kEmulator, "device", "bytes from host");
  ROS_INFO(
      "hil: %.0f frames ok, %.0f CRC, %.0f COBS, %.0f oversized, %.0f dropped; device rx "
      "errors %.0f; %.0f bytes corrupted by the emulator (%.0f bytes from the host)",
      frames_ok, crc, cobs, oversized, dropped, device_rx, injected, from_host);
  EXPECT_GT(crc, 100.0);
  EXPECT_GT(dropped, 1000.0);
  EXPECT_GT(device_rx, 10.0);  // the device counts the host's damaged frames too
  EXPECT_GT(injected, 1000.0);
  // ~1 % per byte: about 30 % of the 36-byte State frames are lost, the rest arrive intact.
  const double lost_share = dropped / (dropped + frames_ok);
  EXPECT_GT(lost_share, 0.15);
  EXPECT_LT(lost_share, 0.5);
  EXPECT_TRUE(obs_.messageHas(kDriver, "link", "degraded")) << obs_.describe(kDriver, "link");
  EXPECT_TRUE(obs_.messageHas(kDriver, "safety", "enabled")) << obs_.describe(kDriver, "safety");
}

int pidOfNode(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, true)) return -1;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue a, r;
  a[0] = ros::this_node::getName();
  if (!client.execute("getPid", a, r) || r.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      r.size() < 3)
    return -1;
  return static_cast<int>(r[2]);
}

// The controller killed (SIGKILL) mid-swing: the device sees zero torque within 20 ms of the last
// command, and the driver's diagnostics report the command timeout.
TEST_F(Hil, ControllerKilled) {
  waitEnabled();
  walk(2, 30.0);
  const int pid = pidOfNode("/walker_control");
  ASSERT_GT(pid, 0) << "cannot find walker_control's pid";
  bool killed = false;
  double kill_s = 0.0;
  bool zero_seen = false;
  double zero_s = 0.0;
  int nonzero_after_zero = 0;
  double torque_at_kill = 0.0;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_command = [&](const walker_msgs::HipTorque& c, double now) {
      if (!killed && std::fabs(c.torque_nm) > 0.2) {  // a torque the device applies now
        ::kill(pid, SIGKILL);
        killed = true;
        kill_s = now;
        torque_at_kill = c.torque_nm;
      }
    };
    obs_.on_truth = [&](const walker_msgs::WalkerState& s) {
      if (!killed) return;
      if (!zero_seen && s.hip_torque_nm == 0.0) {
        zero_seen = true;
        zero_s = s.header.stamp.toSec();
      } else if (zero_seen && s.hip_torque_nm != 0.0) {
        ++nonzero_after_zero;
      }
    };
  }
  ASSERT_TRUE(obs_.waitFor(20.0, [&] { return zero_seen; })) << "killed " << killed;
  // No command after the kill for 0.3 s: the last one received is the last one sent.
  ASSERT_TRUE(
      obs_.waitFor(5.0, [&] { return ros::Time::now().toSec() - obs_.last_command_s > 0.3; }));
  double last_command_s;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    last_command_s = obs_.last_command_s;
  }
  const double to_zero = zero_s - last_command_s;
  ROS_INFO(
      "hil: controller killed at a command of %.3f N m; the device's current was zero %.2f ms "
      "after the last command (%.2f ms after the kill)",
      torque_at_kill, to_zero * 1e3, (zero_s - kill_s) * 1e3);
  RecordProperty("zero_torque_after_last_command_us", static_cast<int>(std::lround(to_zero * 1e6)));
  EXPECT_GT(to_zero, 0.0);
  EXPECT_LT(to_zero, 0.020);
  ASSERT_TRUE(obs_.waitFor(5.0, [this] {
    return obs_.messageHas(kDriver, "safety", "command timeout") &&
           obs_.number(kDriver, "safety", "command timeouts") >= 1.0;
  })) << obs_.describe(kDriver, "safety");
  std::lock_guard<std::mutex> lock(obs_.m);
  EXPECT_EQ(nonzero_after_zero, 0) << "the torque came back without a controller";
  EXPECT_EQ(obs_.status(kDriver, "safety")->level, diagnostic_msgs::DiagnosticStatus::WARN);
  obs_.on_command = nullptr;
  obs_.on_truth = nullptr;
}

// The emulator disconnects (its pseudo-terminal closed for 2 s): the driver reports it, holds
// zero torque, and reconnects when the device comes back; an enable resumes the walk.
TEST_F(Hil, Disconnect) {
  std::string message;
  ASSERT_TRUE(obs_.waitFor(20.0, [this] {
    return obs_.messageHas(kDriver, "safety", "connected");
  })) << obs_.describe(kDriver, "safety");
  ASSERT_TRUE(call("/walker_driver/enable", &message)) << message;  // no auto_enable here
  waitEnabled();
  walk(2, 30.0);
  const double start = wallNow();
  ASSERT_TRUE(call("/walker_emulator/disconnect", &message)) << message;
  ASSERT_TRUE(obs_.waitFor(2.0, [this] {
    return obs_.messageHas(kDriver, "safety", "disconnected");
  })) << obs_.describe(kDriver, "safety");
  const double reported = wallNow() - start;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    EXPECT_EQ(obs_.status(kDriver, "safety")->level, diagnostic_msgs::DiagnosticStatus::ERROR);
    EXPECT_EQ(obs_.number(kDriver, "safety", "torque sent (N m)"), 0.0);
  }
  // No joint states from a lost device (the controller's state_timeout zeroes its command too).
  EXPECT_TRUE(obs_.waitFor(1.5, [this] { return wallNow() - obs_.last_joint_state_s > 0.5; }));
  // While disconnected the device's watchdog has zeroed the current.
  ASSERT_TRUE(obs_.waitFor(1.0, [this] { return obs_.last_truth.hip_torque_nm == 0.0; }));
  // Back after 2 s: the driver reconnects by itself (a second connection) and reports the
  // device's latched watchdog fault; the torque stays zero.
  std::uint64_t joint_states_before;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    joint_states_before = obs_.joint_states;
  }
  ASSERT_TRUE(obs_.waitFor(8.0,
                           [this] {
                             return obs_.number(kDriver, "link", "connections") >= 2.0 &&
                                    !obs_.messageHas(kDriver, "safety", "disconnected");
                           }))
      << obs_.describe(kDriver, "safety") << " / " << obs_.describe(kDriver, "link");
  ROS_INFO("hil: disconnection reported %.3f s after it; reconnected after %.3f s: %s", reported,
           wallNow() - start, obs_.describe(kDriver, "safety").c_str());
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    EXPECT_TRUE(obs_.messageHas(kDriver, "safety", "command_timeout"))
        << obs_.describe(kDriver, "safety");
    EXPECT_GT(obs_.joint_states, joint_states_before);
    EXPECT_EQ(obs_.last_truth.hip_torque_nm, 0.0);
  }
  // The operator clears the fault and restarts the walk.
  ASSERT_TRUE(call("/walker_driver/enable", &message)) << message;
  ASSERT_TRUE(call("/walker_emulator/reset", &message)) << message;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.failures = 0;
  }
  walk(3, 30.0);
}

// The services: enable, e-stop (latched; enable refused until reset_estop), the device's e-stop
// circuit, disable, calibrate (refused while enabled).
TEST_F(Hil, Services) {
  ASSERT_TRUE(obs_.waitFor(20.0, [this] {
    return obs_.messageHas(kDriver, "safety", "connected, disabled");
  })) << obs_.describe(kDriver, "safety");
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    EXPECT_EQ(obs_.last_truth.hip_torque_nm, 0.0);
    EXPECT_EQ(obs_.last_truth.step_index, 0u);  // held in its start pose
  }
  std::string message;
  ASSERT_TRUE(call("/walker_driver/enable", &message)) << message;
  waitEnabled(5.0);
  walk(1, 20.0);
  EXPECT_FALSE(call("/walker_driver/calibrate", &message));
  EXPECT_NE(message.find("disable"), std::string::npos) << message;

  ASSERT_TRUE(call("/walker_driver/estop", &message)) << message;
  ASSERT_TRUE(obs_.waitFor(1.0, [this] { return obs_.messageHas(kDriver, "safety", "e-stop"); }))
      << obs_.describe(kDriver, "safety");
  ASSERT_TRUE(obs_.waitFor(0.5, [this] { return obs_.last_truth.hip_torque_nm == 0.0; }));
  EXPECT_FALSE(call("/walker_driver/enable", &message));
  EXPECT_NE(message.find("reset_estop"), std::string::npos) << message;
  ASSERT_TRUE(call("/walker_driver/reset_estop", &message)) << message;
  ASSERT_TRUE(call("/walker_driver/enable", &message)) << message;
  waitEnabled(5.0);

  ASSERT_TRUE(setBool("/walker_emulator/set_estop", true));
  ASSERT_TRUE(obs_.waitFor(1.0, [this] {
    return obs_.messageHas(kDriver, "safety", "e-stop circuit");
  })) << obs_.describe(kDriver, "safety");
  EXPECT_FALSE(call("/walker_driver/enable", &message));
  EXPECT_NE(message.find("e-stop"), std::string::npos) << message;
  ASSERT_TRUE(setBool("/walker_emulator/set_estop", false));
  ASSERT_TRUE(obs_.waitFor(1.0, [this] {
    return obs_.messageHas(kDriver, "safety", "connected, disabled");
  })) << obs_.describe(kDriver, "safety");

  ASSERT_TRUE(call("/walker_driver/enable", &message)) << message;
  waitEnabled(5.0);
  ASSERT_TRUE(call("/walker_driver/disable", &message)) << message;
  ASSERT_TRUE(obs_.waitFor(1.0, [this] {
    return obs_.messageHas(kDriver, "safety", "connected, disabled");
  })) << obs_.describe(kDriver, "safety");
  // Calibrate: the current pose becomes the calibration pose (hip 0).
  ASSERT_TRUE(call("/walker_driver/calibrate", &message)) << message;
  std::uint64_t after;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    after = obs_.joint_states + 10;
  }
  ASSERT_TRUE(obs_.waitFor(2.0, [&] { return obs_.joint_states > after; }));
  std::lock_guard<std::mutex> lock(obs_.m);
  // The walker, now unpowered, moves on a little: the hip is near its calibrated zero.
  EXPECT_LT(std::fabs(obs_.last_hip_position), 0.05);
}

// A HipTorque stamped 4e9 s (beyond what ros::Duration holds from now: the driver computed now -
// stamp with it, which threw out of the callback and ended the process), one with nsec >= 1e9
// and one from 1970: the driver stays alive, rejects and counts them (not applied), and the walk
// goes on. hil_hostile_stamp.test lets this node publish commands (command_source), so that the
// stamp check, not the source gate, is what rejects them.
TEST_F(Hil, HostileStamp) {
  waitEnabled();
  walk(2, 30.0);
  const int pid = pidOfNode("/walker_driver");
  ASSERT_GT(pid, 0);
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<walker_msgs::HipTorque>("walker/hip_torque", 10);
  ASSERT_TRUE(obs_.waitFor(10.0, [&] { return pub.getNumSubscribers() >= 1; }))
      << "the driver does not subscribe to this node's commands";
  double received0;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    received0 = obs_.number(kDriver, "safety", "commands received");
    EXPECT_EQ(obs_.number(kDriver, "safety", "commands rejected: stamp out of range"), 0.0);
  }
  walker_msgs::HipTorque m;
  m.torque_nm = 5.0;
  m.header.stamp.sec = 4000000000u;  // ~2096: now - stamp is beyond 32-bit seconds
  pub.publish(m);
  m.header.stamp = ros::Time::now();
  m.header.stamp.nsec = 1500000000u;  // malformed
  pub.publish(m);
  m.header.stamp = ros::Time(1, 0);  // 1970
  pub.publish(m);
  ASSERT_TRUE(obs_.waitFor(5.0,
                           [this] {
                             return obs_.number(kDriver, "safety",
                                                "commands rejected: stamp out of range") >= 3.0;
                           }))
      << "driver: " << obs_.describe(kDriver, "safety");
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    EXPECT_EQ(obs_.number(kDriver, "safety", "commands rejected: stamp out of range"), 3.0);
    EXPECT_EQ(obs_.number(kDriver, "safety", "commands rejected: foreign source"), 0.0);
    EXPECT_EQ(obs_.value(kDriver, "safety", "state"), "enabled");
    EXPECT_TRUE(obs_.messageHas(kDriver, "safety", "stamp out of range"))
        << obs_.describe(kDriver, "safety");
    EXPECT_GT(obs_.number(kDriver, "safety", "commands received"), received0);
  }
  // Alive (the same process), publishing, and the controller's commands still drive the walk.
  EXPECT_EQ(pidOfNode("/walker_driver"), pid);
  std::uint64_t joint_states0;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    joint_states0 = obs_.joint_states;
  }
  walk(3, 30.0);
  std::lock_guard<std::mutex> lock(obs_.m);
  EXPECT_GT(obs_.joint_states, joint_states0 + 1000);
}

// A second publisher of walker/hip_torque beside the controller: `torque_nm` at 1 kHz from a
// thread of its own between start() and stop().
class ForeignPublisher {
 public:
  explicit ForeignPublisher(double torque_nm)
      : torque_nm_(torque_nm),
        pub_(nh_.advertise<walker_msgs::HipTorque>("walker/hip_torque", 100)) {}
  ~ForeignPublisher() { stop(); }
  ForeignPublisher(const ForeignPublisher&) = delete;
  ForeignPublisher& operator=(const ForeignPublisher&) = delete;

  std::uint32_t subscribers() const { return pub_.getNumSubscribers(); }
  double torqueNm() const { return torque_nm_; }
  bool running() const { return running_; }
  std::uint64_t published() const { return published_; }

  void start() {
    running_ = true;
    thread_ = std::thread([this] {
      walker_msgs::HipTorque m;
      m.torque_nm = torque_nm_;
      auto next = std::chrono::steady_clock::now();
      while (running_ && ros::ok()) {
        m.header.stamp = ros::Time::now();  // in the window: only the source gate rejects it
        pub_.publish(m);
        ++published_;
        next += std::chrono::milliseconds(1);  // 1 kHz pacing, not a synchronisation
        std::this_thread::sleep_until(next);
      }
    });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

 private:
  const double torque_nm_;
  ros::NodeHandle nh_;
  ros::Publisher pub_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> published_{0};
  std::thread thread_;
};

// The largest torques beside a ForeignPublisher, guarded by the observer's mutex: of the
// controller's commands, and of the device (the ground truth) while the foreign publisher runs.
struct TorqueMaxima {
  double controller_nm = 0.0;
  double applied_nm = 0.0;
  std::uint64_t truths = 0;  // ground-truth samples while the foreign publisher runs
};

// From now on, the observer's command and ground-truth callbacks update `maxima`.
void watchTorques(Observer& obs, const ForeignPublisher& foreign, TorqueMaxima* maxima) {
  std::lock_guard<std::mutex> lock(obs.m);
  obs.on_command = [&foreign, maxima](const walker_msgs::HipTorque& c, double) {
    if (c.torque_nm != foreign.torqueNm())
      maxima->controller_nm = std::max(maxima->controller_nm, std::fabs(c.torque_nm));
  };
  obs.on_truth = [&foreign, maxima](const walker_msgs::WalkerState& t) {
    if (!foreign.running()) return;
    maxima->applied_nm = std::max(maxima->applied_nm, std::fabs(t.hip_torque_nm));
    ++maxima->truths;
  };
}

void unwatchTorques(Observer& obs) {
  std::lock_guard<std::mutex> lock(obs.m);
  obs.on_command = nullptr;
  obs.on_truth = nullptr;
}

std::uint64_t commandsSoFar(Observer& obs) {
  std::lock_guard<std::mutex> lock(obs.m);
  return obs.commands;
}

// The figures of TEST_F(Hil, SecondPublisher): the log and the test's result XML. Call with obs.m
// held.
void reportSecondPublisher(Observer& obs, const ForeignPublisher& foreign,
                           const TorqueMaxima& maxima) {
  ROS_INFO(
      "hil: second publisher: %llu commands of %.0f N m; the device's torque at most %.3f N m, "
      "the controller's commands at most %.3f N m (%llu ground-truth samples); driver: %s",
      static_cast<unsigned long long>(foreign.published()), foreign.torqueNm(), maxima.applied_nm,
      maxima.controller_nm, static_cast<unsigned long long>(maxima.truths),
      obs.describe(kDriver, "safety").c_str());
  testing::Test::RecordProperty("max_applied_torque_mnm",
                                static_cast<int>(std::lround(maxima.applied_nm * 1e3)));
  testing::Test::RecordProperty("max_controller_torque_mnm",
                                static_cast<int>(std::lround(maxima.controller_nm * 1e3)));
}

// A second publisher of walker/hip_torque at 1 kHz with 40 N m beside the controller: the driver
// obeys only the controller (command_source), so the device's current never reflects it; the
// rejected commands are counted and the diagnostics report the second publisher.
TEST_F(Hil, SecondPublisher) {
  waitEnabled();
  walk(2, 30.0);
  constexpr double kForeignNm = 40.0;
  const std::string self = ros::this_node::getName();
  ForeignPublisher foreign(kForeignNm);
  // Subscribed by the driver and by this node's own observer.
  ASSERT_TRUE(obs_.waitFor(10.0, [&] { return foreign.subscribers() >= 2; }))
      << "the driver does not subscribe to this node's commands";
  TorqueMaxima maxima;  // from now on the controller's commands; the device's beside `foreign`
  const ScopeExit unwatch([this] { unwatchTorques(obs_); });
  watchTorques(obs_, foreign, &maxima);
  // The device's torque is compared with the controller's commands from 0.1 s before the second
  // publisher starts (the torque applied at its start answers commands sent just before).
  const std::uint64_t commands0 = commandsSoFar(obs_);
  ASSERT_TRUE(obs_.waitFor(5.0, [&] { return obs_.commands >= commands0 + 100; }))
      << "the controller does not publish";
  foreign.start();
  walk(3, 30.0);  // the walk goes on beside it
  const bool reported = obs_.waitFor(5.0, [&] {
    return obs_.number(kDriver, "safety", "commands rejected: foreign source") >= 1000.0 &&
           obs_.messageHas(kDriver, "safety", "publishers on");
  });
  foreign.stop();
  std::lock_guard<std::mutex> lock(obs_.m);
  reportSecondPublisher(obs_, foreign, maxima);
  EXPECT_TRUE(reported) << obs_.describe(kDriver, "safety");
  ASSERT_GT(maxima.truths, 200u);
  ASSERT_LT(maxima.controller_nm, 8.0);  // below the driver's 9 N m clamp: the test can tell
  EXPECT_LE(maxima.applied_nm, maxima.controller_nm + 0.01)
      << "the device applied the second publisher's torque";
  EXPECT_GE(obs_.number(kDriver, "safety", "command publishers"), 2.0);
  EXPECT_EQ(obs_.value(kDriver, "safety", "last foreign source"), self);
  EXPECT_EQ(obs_.status(kDriver, "safety")->level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(obs_.value(kDriver, "safety", "state"), "enabled");
}

// The device's e-stop pressed and released while the controller publishes, with auto_enable:
// the driver stays disabled with zero current (2 s here) until the operator's ~enable.
TEST_F(Hil, EstopRelease) {
  waitEnabled();
  walk(1, 30.0);
  ASSERT_TRUE(setBool("/walker_emulator/set_estop", true));
  ASSERT_TRUE(obs_.waitFor(2.0, [this] {
    return obs_.messageHas(kDriver, "safety", "e-stop circuit");
  })) << obs_.describe(kDriver, "safety");
  ASSERT_TRUE(obs_.waitFor(1.0, [this] { return obs_.last_truth.hip_torque_nm == 0.0; }));
  // For 2 s after the release: the controller publishes, the device's current stays zero and
  // the driver never enables.
  double released = -1.0;  // guarded by obs_.m
  std::uint64_t commands0;
  int nonzero = 0;
  double first_nonzero_s = -1.0;
  const ScopeExit cleanup([this] {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = nullptr;
  });
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = [&](const walker_msgs::WalkerState& t) {
      if (released >= 0.0 && t.hip_torque_nm != 0.0 && nonzero++ == 0) {
        first_nonzero_s = wallNow() - released;
      }
    };
  }
  ASSERT_TRUE(setBool("/walker_emulator/set_estop", false));
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    released = wallNow();
    commands0 = obs_.commands;
  }
  const bool broke = obs_.waitFor(
      2.0, [&] { return nonzero > 0 || obs_.value(kDriver, "safety", "state") == "enabled"; });
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = nullptr;
    EXPECT_FALSE(broke) << "after the release the driver is " << obs_.describe(kDriver, "safety")
                        << " (" << wallNow() - released << " s after it); the device applied "
                        << "torque " << first_nonzero_s << " s after it";
    EXPECT_EQ(nonzero, 0);
    EXPECT_GT(obs_.commands, commands0 + 500) << "the controller did not publish";
    EXPECT_TRUE(obs_.messageHas(kDriver, "safety", "connected, disabled"))
        << obs_.describe(kDriver, "safety");
    EXPECT_EQ(obs_.value(kDriver, "safety", "state"), "connected, disabled");
    EXPECT_EQ(obs_.value(kDriver, "safety", "enable required (after an e-stop or disable)"),
              "True");
  }
  // The operator's enable brings torque back: the walk starts again.
  std::string message;
  ASSERT_TRUE(call("/walker_driver/enable", &message)) << message;
  waitEnabled(5.0);
  ASSERT_TRUE(call("/walker_emulator/reset", &message)) << message;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.failures = 0;
  }
  walk(2, 30.0);
}

// Section 5 in emulation (docs/reproduction.md): the robot of walker.urdf (knee offsets 2 deg),
// heel-strike factor 0.94, 0.8 deg slope, the eq.-(10) estimate. At k = 3 (Section 5.2's "near
// 3.0") it walks; the mean of the last 10 steps (5 of each leg) against the paper's 1.9 s,
// 0.28 m, 0.29 m/s.
TEST_F(Hil, Section5Walks) {
  waitEnabled();
  walk(30, 100.0);
  std::lock_guard<std::mutex> lock(obs_.m);
  double length = 0.0, duration = 0.0;
  for (std::size_t i = obs_.steps.size() - 10; i < obs_.steps.size(); ++i) {
    length += obs_.steps[i].step_length_m / 10.0;
    duration += obs_.steps[i].step_duration_s / 10.0;
  }
  const double period = 2.0 * duration;
  const double speed = length / duration;
  ROS_INFO(
      "hil: Section 5 in emulation: %d steps; period %.3f s, step %.3f m, speed %.3f m/s "
      "(paper: 1.9 s, 0.28 m, 0.29 m/s)",
      obs_.heel_strikes, period, length, speed);
  RecordProperty("period_ms", static_cast<int>(std::lround(period * 1e3)));
  RecordProperty("step_length_mm", static_cast<int>(std::lround(length * 1e3)));
  RecordProperty("speed_mm_per_s", static_cast<int>(std::lround(speed * 1e3)));
  // The two gaits seen (docs/reproduction.md): 1.75 s / 0.253 m and 1.72 s / 0.227 m.
  EXPECT_GT(period, 1.6);
  EXPECT_LT(period, 1.9);
  EXPECT_GT(length, 0.20);
  EXPECT_LT(length, 0.30);
}

// At Section 5.3's experimental gain k = 7 the emulated robot does not walk: it falls within a
// few steps (the reproduction's finding, docs/reproduction.md).
TEST_F(Hil, Section5AtK7Falls) {
  waitEnabled();
  ASSERT_TRUE(obs_.waitFor(40.0, [this] { return obs_.failures > 0 || obs_.heel_strikes >= 20; }));
  std::lock_guard<std::mutex> lock(obs_.m);
  ROS_INFO("hil: Section 5 at k = 7: %s after %d heel strikes", obs_.failure.c_str(),
           obs_.heel_strikes);
  EXPECT_EQ(obs_.failures, 1);
  EXPECT_LT(obs_.heel_strikes, 20);
}

// Runs `exe args...` with the test's master; returns the exit status and the output.
int runNode(const std::string& exe, const std::vector<std::string>& args, std::string* output) {
  return walker_ros_utils::runCapturing(exe, args, output, 20.0);
}

using walker_ros_utils::siblingExecutable;

// Fail-fast parameters: every bad parameter is named with its resolved name and allowed range,
// and the node exits with 1 instead of limping on.
TEST(HilParameters, BadParametersStopTheNodesWithTheirNames) {
  std::string out;
  const int code =
      runNode(siblingExecutable("walker_driver_node"),
              {"__name:=bad_driver", "_max_torque:=-1.0", "_baud:=12345", "_heartbeat_period:=0.05",
               "_command_timeout:=.nan", "_command_source:=5", "_max_command_stamp_age:=0"},
              &out);
  EXPECT_EQ(code, 1) << out;
  for (const char* name : {"/bad_driver/max_torque", "/bad_driver/baud",
                           "/bad_driver/heartbeat_period", "/bad_driver/command_timeout"}) {
    EXPECT_NE(out.find(name), std::string::npos) << name << " not named in:\n" << out;
  }
  EXPECT_NE(out.find("/bad_driver/command_source must be a node name"), std::string::npos) << out;
  EXPECT_NE(out.find("/bad_driver/max_command_stamp_age = 0 is out of range"), std::string::npos)
      << out;
  EXPECT_NE(out.find("allowed (0, 0.01] s"), std::string::npos) << out;
  EXPECT_NE(out.find("921600"), std::string::npos) << out;  // the supported rates are listed

  out.clear();
  const int emulator_code = runNode(siblingExecutable("walker_emulator"),
                                    {"__name:=bad_emulator", "_corrupt_byte_rate:=0.9",
                                     "_state_rate:=50", "_initial_stance:=left"},
                                    &out);
  EXPECT_EQ(emulator_code, 1) << out;
  for (const char* name : {"/bad_emulator/corrupt_byte_rate", "/bad_emulator/state_rate",
                           "/bad_emulator/initial_stance"}) {
    EXPECT_NE(out.find(name), std::string::npos) << name << " not named in:\n" << out;
  }
}

// Every entry of the two nodes' parameter tables is read through the checker with the table's
// range: a bad value for each at once, and the node names each one, with its full name and range.
void expectEveryBadValueRefused(const std::string& exe, const std::string& node,
                                const walker_ros_utils::ParamTable& table,
                                const std::set<std::string>& skip) {
  const std::vector<walker_ros_utils::BadValue> bad =
      walker_ros_utils::badValues(table, node, skip);
  std::vector<std::string> args{"__name:=" + node.substr(1)};
  for (const auto& b : bad) args.push_back(b.arg);
  std::string out;
  EXPECT_EQ(runNode(siblingExecutable(exe), args, &out), 1) << out;
  for (const auto& b : bad) {
    EXPECT_NE(out.find(b.expected), std::string::npos)
        << b.arg << ": '" << b.expected << "' not in:\n"
        << out;
  }
}

TEST(HilParameters, EveryTableEntryIsRefusedOutOfItsRange) {
  // command_source (a name or a list) has its own reading and message (the test above).
  expectEveryBadValueRefused("walker_driver_node", "/table_driver", walker_driver::driverParams(),
                             {"command_source"});
  expectEveryBadValueRefused("walker_emulator", "/table_emulator", walker_driver::emulatorParams(),
                             {});
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "walker_driver_hil_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
