// walker_emulator_hil_test: the test node of the hardware-in-the-loop rostests (test/hil/*.test,
// one .test per behaviour, each picking its case with --gtest_filter and carrying its own time
// limit). The system under test is launch/hardware.launch (test/hil/hil_system.launch): the
// emulator on a pseudo-terminal, walker_driver's driver, and the unchanged controller. The test
// observes the emulator's ground truth (~ground_truth, ~gait_event: the device's view, which the
// driver never uses), /joint_states, walker/hip_torque and /diagnostics, and calls the services.
// Every wait is on a condition with a deadline; nothing sleeps to synchronise.
#include <sensor_msgs/Imu.h>

#include "hil_fixture.h"

namespace walker_driver_hil {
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
  // The simulator's joint list: the URDF's mimic outer_knee_right is walker_state_publisher's.
  EXPECT_EQ(obs_.last_joint_names,
            std::vector<std::string>(walker_control::kWalkerJointNames.begin(),
                                     walker_control::kWalkerJointNames.end()));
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

// The controller killed (SIGKILL) mid-swing: the device's current goes to zero a command timeout
// (20 ms) after the last command and stays zero, and the driver's diagnostics report the command
// timeout. The test sees the last command when it reaches this node, not when it reaches the
// driver (another process: under load their receipts differ by ms; CI measured 22.5 ms once), and
// the zero a driver poll (1 ms) and a device tick (1 ms) later: hence the bound 20 + 5 ms, which a
// timeout of twice the configured one, or none, still fails. Before the timeout the last command
// is still applied, and a current may read zero on the way (a command through zero, a 0 mA
// rounding): what counts is where the final run of zeros starts.
TEST_F(Hil, ControllerKilled) {
  waitEnabled();
  walk(2, 30.0);
  const int pid = pidOfNode("/walker_control");
  ASSERT_GT(pid, 0) << "cannot find walker_control's pid";
  bool killed = false;
  double kill_s = 0.0;
  double torque_at_kill = 0.0;
  std::vector<std::pair<double, double>> truth;  // (stamp, device torque) after the kill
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
      if (killed) truth.emplace_back(s.header.stamp.toSec(), s.hip_torque_nm);
    };
  }
  ASSERT_TRUE(obs_.waitFor(20.0, [&] { return killed; }));
  // No command after the kill for 0.3 s: the last one received is the last one sent.
  ASSERT_TRUE(
      obs_.waitFor(5.0, [&] { return ros::Time::now().toSec() - obs_.last_command_s > 0.3; }));
  ASSERT_TRUE(obs_.waitFor(5.0, [this] {
    return obs_.messageHas(kDriver, "safety", "command timeout") &&
           obs_.number(kDriver, "safety", "command timeouts") >= 1.0;
  })) << obs_.describe(kDriver, "safety");
  std::lock_guard<std::mutex> lock(obs_.m);
  obs_.on_command = nullptr;
  obs_.on_truth = nullptr;
  ASSERT_FALSE(truth.empty());
  ASSERT_EQ(truth.back().second, 0.0)
      << "no zero torque " << truth.back().first - kill_s << " s after the kill";
  size_t first_zero = truth.size() - 1;  // of the final run of zeros
  while (first_zero > 0 && truth[first_zero - 1].second == 0.0) --first_zero;
  const double zero_s = truth[first_zero].first;
  const double to_zero = zero_s - obs_.last_command_s;
  ROS_INFO(
      "hil: controller killed at a command of %.3f N m; the device's current was zero for good "
      "%.2f ms after the last command (%.2f ms after the kill), for the %.2f s observed since",
      torque_at_kill, to_zero * 1e3, (zero_s - kill_s) * 1e3, truth.back().first - zero_s);
  RecordProperty("zero_torque_after_last_command_us", static_cast<int>(std::lround(to_zero * 1e6)));
  EXPECT_GT(to_zero, 0.0);
  EXPECT_LT(to_zero, 0.020 + 0.005) << "the torque went on (or came back) without a controller";
  EXPECT_GT(truth.back().first - zero_s, 0.25);  // the 0.3 s without commands, less the 25 ms
  EXPECT_EQ(obs_.status(kDriver, "safety")->level, diagnostic_msgs::DiagnosticStatus::WARN);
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

// The motor encoder breaks mid-swing (the emulator's ~set_encoder_fault: from its next State
// frame it reads -2^31 counts, a jump of ~135000 rad at the hip): measured at the device, the
// driver's zero current arrives before the device's next sample (one device period: no State
// frame after the broken one carries a current), the torque
// stays zero, the driver reports "fault" naming the hip, the count and the bound, the controller
// rejects the implausible joint states, and ~enable is refused until the encoder reads again.
// Before, the driver forwarded the saturated command (the amplifier's 3000 mA), state "enabled".
TEST_F(Hil, EncoderFault) {
  waitEnabled();
  walk(1, 30.0);
  ASSERT_TRUE(obs_.waitFor(20.0, [this] { return std::fabs(obs_.last_truth.hip_torque_nm) > 0.5; }))
      << "no torque at the device";
  ASSERT_TRUE(setBool("/walker_emulator/set_encoder_fault", true));
  const char* kZeroAfter = "encoder fault: zero current received after (ms)";
  ASSERT_TRUE(
      obs_.waitFor(5.0, [&] { return obs_.number(kEmulator, "device", kZeroAfter) >= 0.0; }))
      << "the device never received a zero current: " << obs_.describe(kEmulator, "device");
  ASSERT_TRUE(obs_.waitFor(3.0, [this] {
    return obs_.value(kDriver, "safety", "state") == "fault";
  })) << obs_.describe(kDriver, "safety");
  const double period_ms = 1e3 / obs_.number(kEmulator, "device", "state rate (Hz)");
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    const double current_ma =
        obs_.number(kEmulator, "device", "encoder fault: current at its first frame (mA)");
    const double zero_after_ms = obs_.number(kEmulator, "device", kZeroAfter);
    ROS_INFO(
        "hil: encoder broken at %.0f mA; the device had zero current %.3f ms after the "
        "broken frame (its period %.3f ms)",
        current_ma, zero_after_ms, period_ms);
    RecordProperty("zero_current_after_broken_frame_us",
                   static_cast<int>(std::lround(zero_after_ms * 1e3)));
    ASSERT_NE(current_ma, 0.0) << "no current when the encoder broke: nothing to show";
    // Within one device period: the device's next sample already has zero current. (The time
    // itself, 0.3-1.0 ms here, includes the emulator's own wake-ups on a loaded machine.)
    EXPECT_EQ(obs_.number(kEmulator, "device", "encoder fault: frames after it with a current"),
              0.0)
        << "zero current " << zero_after_ms << " ms after the broken frame";
    EXPECT_GE(obs_.number(kDriver, "safety", "implausible readings: count jump"), 1.0);
    EXPECT_EQ(obs_.number(kDriver, "safety", "reading faults latched"), 1.0);
    // From the hip's count to -2^31, taken modulo 2^32 (protocol.md 8): about +-2^31 counts.
    EXPECT_TRUE(
        obs_.messageHas(kDriver, "safety", "fault: implausible reading: hip encoder jumped "))
        << obs_.describe(kDriver, "safety");
    EXPECT_TRUE(obs_.messageHas(kDriver, "safety", " counts: hip moved "))
        << obs_.describe(kDriver, "safety");
    EXPECT_EQ(obs_.status(kDriver, "safety")->level, diagnostic_msgs::DiagnosticStatus::ERROR);
  }
  // The torque stays zero while the controller is there and auto_enable is on.
  int truths = 0, with_torque = 0;
  const ScopeExit cleanup([this] {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = nullptr;
  });
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = [&](const walker_msgs::WalkerState& t) {
      ++truths;
      with_torque += t.hip_torque_nm != 0.0 ? 1 : 0;
    };
  }
  EXPECT_FALSE(obs_.waitFor(0.5, [&] { return with_torque > 0; }));
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = nullptr;
    EXPECT_GT(truths, 100);
    EXPECT_EQ(with_torque, 0);
  }
  // The controller rejects the implausible joint states itself.
  ASSERT_TRUE(obs_.waitFor(3.0, [this] {
    for (const auto& d : obs_.diag) {
      if (d.first.find("self-excitation controller") == std::string::npos) continue;
      for (const auto& kv : d.second.values) {
        if (kv.key == "rejected: implausible angle or rate" && std::stod(kv.value) > 0) return true;
      }
    }
    return false;
  })) << "the controller did not count implausible joint states";
  std::string message;
  EXPECT_FALSE(call("/walker_driver/enable", &message));
  EXPECT_NE(message.find("the readings are still implausible (hip angle -134930 rad"),
            std::string::npos)
      << message;
  // The encoder reads again: once the readings are plausible, the operator's enable clears the
  // fault, and the walker, carried back by ~reset (no count jump), walks.
  ASSERT_TRUE(setBool("/walker_emulator/set_encoder_fault", false));
  ASSERT_TRUE(obs_.waitFor(5.0, [this] {
    return obs_.value(kDriver, "safety", "readings plausible now") == "True";
  })) << obs_.describe(kDriver, "safety");
  EXPECT_EQ(obs_.value(kDriver, "safety", "state"), "fault");  // not by itself
  ASSERT_TRUE(call("/walker_driver/enable", &message)) << message;
  waitEnabled(5.0);
  ASSERT_TRUE(call("/walker_emulator/reset", &message)) << message;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.failures = 0;
  }
  walk(2, 30.0);
  std::lock_guard<std::mutex> lock(obs_.m);
  EXPECT_EQ(obs_.number(kDriver, "safety", "reading faults latched"), 1.0);
  EXPECT_EQ(obs_.value(kDriver, "safety", "state"), "enabled");
}

// walker_gait_estimator (started by walker_driver's hardware.launch) against the emulator's
// ground truth over 40 steps: every true heel strike found once, the same count, each within 5 ms
// with the right new stance leg, its step length (the feet's distance from the URDF's links and
// the encoder angles at the located impact) within 1 cm; knee strikes too. The estimator sees only
// /joint_states (and walker/hip_torque); its events come a fit window (80 ms) after the impact.
// Its leg odometry (the estimated state's hip_position_m) against the emulator's hip: the drift
// over the 40 steps and per step, no jump.
TEST_F(Hil, GaitEstimatorMatchesTheGroundTruth) {
  std::vector<walker_msgs::GaitEvent> estimated;
  std::uint64_t estimated_states = 0;
  bool non_finite_state = false;
  struct PathPoint {
    double t_s, x_m, z_m;
  };
  std::vector<PathPoint> odometry, truth_path;  // the estimator's hip, the emulator's
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = [&](const walker_msgs::WalkerState& m) {
      truth_path.push_back({m.header.stamp.toSec(), m.hip_position_m.x, m.hip_position_m.z});
    };
  }
  const ScopeExit no_truth_callback([this] {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = nullptr;
  });
  ros::NodeHandle nh;
  const ros::Subscriber events = nh.subscribe<walker_msgs::GaitEvent>(
      "/walker/gait_event", 1000, [&](const walker_msgs::GaitEvent::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(obs_.m);
        estimated.push_back(*m);
        obs_.cv.notify_all();
      });
  const ros::Subscriber states = nh.subscribe<walker_msgs::WalkerState>(
      "/walker/estimated_state", 5000, [&](const walker_msgs::WalkerState::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(obs_.m);
        ++estimated_states;
        for (int k = 0; k < 3; ++k)
          non_finite_state |= !std::isfinite(m->theta_rad[k]) || !std::isfinite(m->omega_radps[k]);
        non_finite_state |=
            !std::isfinite(m->hip_position_m.x) || !std::isfinite(m->hip_position_m.z);
        odometry.push_back({m->header.stamp.toSec(), m->hip_position_m.x, m->hip_position_m.z});
      });
  waitEnabled();
  ASSERT_TRUE(obs_.waitFor(20.0, [&] { return events.getNumPublishers() > 0; }))
      << "walker_gait_estimator publishes no walker/gait_event";
  // Ground truth from the second true heel strike on (the estimator needs a flexion's onset and
  // 40 ms of samples before it), 40 steps.
  walk(2, 30.0);
  double from_s;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    from_s = obs_.steps.back().header.stamp.toSec() + 0.1;
  }
  walk(41, 120.0);
  double to_s;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    to_s = obs_.steps.back().header.stamp.toSec() + 0.01;
  }
  // The estimator's heel strike of the last true one: a fit window later.
  ASSERT_TRUE(obs_.waitFor(5.0, [&] {
    for (const auto& e : estimated)
      if (e.type == walker_msgs::GaitEvent::HEEL_STRIKE && e.header.stamp.toSec() > to_s - 0.02)
        return true;
    return false;
  })) << "no estimated heel strike near the last true one";

  std::lock_guard<std::mutex> lock(obs_.m);
  std::vector<walker_msgs::GaitEvent> truth, found, found_knee;
  for (const auto& e : obs_.steps) {
    const double t = e.header.stamp.toSec();
    if (t > from_s && t < to_s) truth.push_back(e);
  }
  for (const auto& e : estimated) {
    const double t = e.header.stamp.toSec();
    if (t > from_s - 0.005 && t < to_s + 0.005)
      (e.type == walker_msgs::GaitEvent::HEEL_STRIKE ? found : found_knee).push_back(e);
  }
  ASSERT_GE(truth.size(), 40u);
  EXPECT_EQ(found.size(), truth.size());
  double worst_dt = 0.0, worst_dl = 0.0, sum_dt = 0.0;
  for (const auto& f : found) {
    const auto nearest = std::min_element(
        truth.begin(), truth.end(), [&](const walker_msgs::GaitEvent& a, const auto& b) {
          return std::abs((a.header.stamp - f.header.stamp).toSec()) <
                 std::abs((b.header.stamp - f.header.stamp).toSec());
        });
    const double dt = (f.header.stamp - nearest->header.stamp).toSec();
    const double dl = f.step_length_m - nearest->step_length_m;
    worst_dt = std::max(worst_dt, std::abs(dt));
    worst_dl = std::max(worst_dl, std::abs(dl));
    sum_dt += dt;
    EXPECT_LT(std::abs(dt), 5e-3) << "estimated heel strike at " << f.header.stamp;
    EXPECT_LT(std::abs(dl), 0.01) << "estimated heel strike at " << f.header.stamp;
    EXPECT_EQ(f.stance_leg, nearest->stance_leg) << "the stance leg before it";
  }
  // Every step has a knee strike (phase 1 -> 2) between its heel strikes.
  EXPECT_GE(found_knee.size() + 1, truth.size());
  EXPECT_LE(found_knee.size(), truth.size() + 1);
  EXPECT_GT(estimated_states, 1000u);
  EXPECT_FALSE(non_finite_state);
  // The leg odometry against the emulator's hip, from the first true heel strike of the window:
  // its drift at each true heel strike; and its path never jumps.
  auto at = [](const std::vector<PathPoint>& path, double t) {  // linear between its samples
    const auto it = std::lower_bound(path.begin(), path.end(), t,
                                     [](const PathPoint& p, double x) { return p.t_s < x; });
    if (it == path.end()) return path.back();
    if (it == path.begin() || it->t_s == t) return *it;
    const PathPoint &b = *it, &a = *(it - 1);
    const double w = (t - a.t_s) / (b.t_s - a.t_s);
    return PathPoint{t, a.x_m + w * (b.x_m - a.x_m), a.z_m + w * (b.z_m - a.z_m)};
  };
  ASSERT_FALSE(odometry.empty());
  ASSERT_FALSE(truth_path.empty());
  const PathPoint est0 = at(odometry, truth.front().header.stamp.toSec());
  const PathPoint true0 = at(truth_path, truth.front().header.stamp.toSec());
  double drift_m = 0.0, worst_step_drift_m = 0.0, previous_drift_m = 0.0;
  for (const auto& h : truth) {
    const double t = h.header.stamp.toSec();
    drift_m = (at(odometry, t).x_m - est0.x_m) - (at(truth_path, t).x_m - true0.x_m);
    worst_step_drift_m = std::max(worst_step_drift_m, std::abs(drift_m - previous_drift_m));
    previous_drift_m = drift_m;
  }
  const double travel_m = at(truth_path, truth.back().header.stamp.toSec()).x_m - true0.x_m;
  // No jump: between two estimated states the hip moves no more than it can in the longest gap
  // of the stamps a busy host makes (0.6 m/s for some 20 ms), far less than a step (0.16 m).
  double largest_move_m = 0.0;
  for (std::size_t i = 1; i < odometry.size(); ++i)
    if (odometry[i].t_s > from_s)
      largest_move_m = std::max(largest_move_m, std::hypot(odometry[i].x_m - odometry[i - 1].x_m,
                                                           odometry[i].z_m - odometry[i - 1].z_m));
  const double steps = static_cast<double>(truth.size() - 1);
  EXPECT_GT(travel_m, 1.0);
  EXPECT_LT(std::abs(drift_m) / steps, 0.005) << "drift " << drift_m << " m over " << steps;
  EXPECT_LT(worst_step_drift_m, 0.01);
  EXPECT_LT(largest_move_m, 0.02) << "the odometry jumps";
  RecordProperty("odometry_drift_um", static_cast<int>(std::lround(drift_m * 1e6)));
  RecordProperty("odometry_worst_step_drift_um",
                 static_cast<int>(std::lround(worst_step_drift_m * 1e6)));
  RecordProperty("odometry_travel_mm", static_cast<int>(std::lround(travel_m * 1e3)));
  RecordProperty("odometry_largest_move_um", static_cast<int>(std::lround(largest_move_m * 1e6)));
  ROS_INFO(
      "hil: odometry over %.0f steps (%.3f m): drift %.2f mm (%.3f mm per step), worst step "
      "%.2f mm, largest move between two states %.2f mm",
      steps, travel_m, drift_m * 1e3, drift_m * 1e3 / steps, worst_step_drift_m * 1e3,
      largest_move_m * 1e3);
  const double mean_dt = found.empty() ? 0.0 : sum_dt / static_cast<double>(found.size());
  RecordProperty("heel_strikes_compared", static_cast<int>(truth.size()));
  RecordProperty("worst_time_error_us", static_cast<int>(std::lround(worst_dt * 1e6)));
  RecordProperty("mean_time_error_us", static_cast<int>(std::lround(mean_dt * 1e6)));
  RecordProperty("worst_step_length_error_um", static_cast<int>(std::lround(worst_dl * 1e6)));
  ROS_INFO(
      "hil: estimator %zu heel strikes, truth %zu; time error worst %.3f ms, mean %.3f ms; step "
      "length error worst %.2f mm; %zu knee strikes",
      found.size(), truth.size(), worst_dt * 1e3, mean_dt * 1e3, worst_dl * 1e3, found_knee.size());
}

// walker_gait_estimator with ~imu_topic (hil_gait_estimator_imu.test): an IMU on base_link made
// from the emulator's ground truth (base_link's pitch: the outer thighs' paper angle, a level
// floor), every 20th sample preceded by a hostile one (a NaN, a non-unit quaternion, one stamped
// an hour ahead or before the last, in turn). The odometry takes the IMU's pitch (diagnostics),
// refuses and counts the hostile samples, stays finite and never jumps, and follows the emulator's
// hip over 20 steps.
TEST_F(Hil, GaitEstimatorTakesTheImusPitchAndRefusesHostileSamples) {
  ros::NodeHandle nh;
  ros::Publisher imu = nh.advertise<sensor_msgs::Imu>("/walker/imu", 1000);
  std::uint64_t sent = 0, hostile = 0;
  struct PathPoint {
    double t_s, x_m, z_m;
  };
  std::vector<PathPoint> odometry, truth_path;
  bool non_finite_state = false;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = [&](const walker_msgs::WalkerState& m) {
      truth_path.push_back({m.header.stamp.toSec(), m.hip_position_m.x, m.hip_position_m.z});
      const double pitch =
          m.slope_rad + (m.stance_leg == walker_msgs::WalkerState::LEG_OUTER ? m.theta_rad[0] - M_PI
                                                                             : m.theta_rad[1]);
      sensor_msgs::Imu msg;
      msg.header.stamp = m.header.stamp;
      msg.header.frame_id = "base_link";
      msg.orientation.y = std::sin(0.5 * pitch);
      msg.orientation.w = std::cos(0.5 * pitch);
      if (++sent % 20 == 0) {
        sensor_msgs::Imu bad = msg;
        switch ((sent / 20) % 4) {
          case 0:
            bad.orientation.x = std::nan("");
            break;
          case 1:
            bad.orientation.w *= 1.5;
            break;
          case 2:
            bad.header.stamp += ros::Duration(3600.0);
            break;
          default:
            bad.header.stamp -= ros::Duration(0.5);
            break;
        }
        imu.publish(bad);
        ++hostile;
      }
      imu.publish(msg);
    };
  }
  const ScopeExit no_truth_callback([this] {
    std::lock_guard<std::mutex> lock(obs_.m);
    obs_.on_truth = nullptr;
  });
  const ros::Subscriber states = nh.subscribe<walker_msgs::WalkerState>(
      "/walker/estimated_state", 5000, [&](const walker_msgs::WalkerState::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(obs_.m);
        non_finite_state |=
            !std::isfinite(m->hip_position_m.x) || !std::isfinite(m->hip_position_m.z);
        odometry.push_back({m->header.stamp.toSec(), m->hip_position_m.x, m->hip_position_m.z});
      });
  waitEnabled();
  walk(2, 30.0);
  double from_s, x0_est, x0_true;
  {
    std::lock_guard<std::mutex> lock(obs_.m);
    ASSERT_FALSE(odometry.empty());
    from_s = odometry.back().t_s;
    x0_est = odometry.back().x_m;
    x0_true = truth_path.back().x_m;
  }
  walk(20, 60.0);
  const char* kEstimator = "walker_gait_estimator";
  const char* kTask = "gait estimator";
  // The estimator's diagnostics once they count this walk's samples.
  ASSERT_TRUE(obs_.waitFor(
      5.0, [&] { return obs_.number(kEstimator, kTask, "IMU samples accepted") > 1000.0; }))
      << "diagnostics: " << obs_.describe(kEstimator, kTask);
  std::lock_guard<std::mutex> lock(obs_.m);
  EXPECT_EQ(obs_.value(kEstimator, kTask, "pitch"), "the IMU's");
  const double orientations =
      obs_.number(kEstimator, kTask, "rejected IMU: orientation (none, non-finite, not unit)");
  const double stamps = obs_.number(kEstimator, kTask, "rejected IMU: stamp out of range");
  const double out_of_order = obs_.number(kEstimator, kTask, "rejected IMU: out of order");
  EXPECT_GT(orientations, 0.0);
  EXPECT_GT(stamps, 0.0);
  EXPECT_GT(out_of_order, 0.0);
  EXPECT_FALSE(non_finite_state);
  double largest_move_m = 0.0;
  for (std::size_t i = 1; i < odometry.size(); ++i)
    if (odometry[i].t_s > from_s)
      largest_move_m = std::max(largest_move_m, std::hypot(odometry[i].x_m - odometry[i - 1].x_m,
                                                           odometry[i].z_m - odometry[i - 1].z_m));
  const double travel_est = odometry.back().x_m - x0_est;
  const double travel_true = truth_path.back().x_m - x0_true;
  EXPECT_GT(travel_true, 1.0);
  EXPECT_LT(std::abs(travel_est - travel_true), 0.05 * travel_true)
      << "odometry " << travel_est << " m, the emulator's hip " << travel_true << " m";
  EXPECT_LT(largest_move_m, 0.02) << "the odometry jumps";
  RecordProperty("imu_sent", static_cast<int>(sent));
  RecordProperty("imu_hostile_sent", static_cast<int>(hostile));
  RecordProperty("imu_refused", static_cast<int>(orientations + stamps + out_of_order));
  RecordProperty("odometry_travel_mm", static_cast<int>(std::lround(travel_est * 1e3)));
  RecordProperty("truth_travel_mm", static_cast<int>(std::lround(travel_true * 1e3)));
  RecordProperty("odometry_largest_move_um", static_cast<int>(std::lround(largest_move_m * 1e6)));
  ROS_INFO(
      "hil: IMU pitch: %llu samples sent, %llu hostile (refused: %.0f orientations, %.0f stamps, "
      "%.0f out of order); odometry %.3f m against the emulator's hip %.3f m over 20 steps; "
      "largest move between two states %.2f mm",
      static_cast<unsigned long long>(sent), static_cast<unsigned long long>(hostile), orientations,
      stamps, out_of_order, travel_est, travel_true, largest_move_m * 1e3);
}

}  // namespace walker_driver_hil

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "walker_emulator_hil_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
