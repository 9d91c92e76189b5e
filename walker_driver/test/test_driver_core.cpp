// DriverCore without ROS, one TEST per behaviour (the diff_drive_controller habit): a fake
// device encodes State and Ack frames, a host-direction decoder reads what the core sends, and
// the clock is a double the test advances.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "walker_driver/driver_core.h"

namespace walker_driver {
namespace {

using protocol::Ack;
using protocol::AckResult;
using protocol::Frame;
using protocol::FrameType;
using protocol::StateFrame;
using protocol::TorqueCommand;
namespace status = protocol::status;
namespace fault = protocol::fault;

using protocol::kPi;
constexpr double kTick = 0.001;  // 1 kHz state frames

class Harness {
 public:
  explicit Harness(const DriverConfig& config = DriverConfig()) : core(config) {
    EXPECT_EQ(config.validate(), "");
    core.onPortOpened(t);
    pump();
  }

  // The device sends a State frame now.
  void state(StateFrame s) {
    s.device_time_us = device_us;
    s.status |= device_status;
    if (s.faults != 0) s.status |= status::kFault;
    s.last_command_seq = last_host_seq;
    s.last_command_age_us = 100;
    if (have_host_seq) s.status |= status::kCommandValid;
    deviceSend(s);
  }
  void deviceSend(const protocol::Payload& p) {
    std::uint8_t buf[protocol::kMaxWireFrameSize];
    const std::size_t n = device_encoder.encode(p, buf, sizeof(buf));
    core.onBytes(buf, n, t, [this](const JointSample& s) { samples.push_back(s); });
    pump();
  }
  void ack(std::uint16_t seq, FrameType type, AckResult r = AckResult::kAccepted) {
    deviceSend(Ack{seq, static_cast<std::uint8_t>(type), static_cast<std::uint8_t>(r)});
  }
  // Collects what the host sends now.
  void pump() {
    std::uint8_t buf[DriverCore::kPollBufferSize];
    const std::size_t n = core.poll(t, buf, sizeof(buf));
    host_rx.feed(buf, n, [this](const Frame& f) {
      sent.push_back({t, f});
      last_host_seq = f.seq;
      have_host_seq = true;
    });
  }
  // Advances the clock in steps of dt, with a State frame each step while `streaming`.
  void run(double duration, double dt = kTick) {
    const int steps = static_cast<int>(std::lround(duration / dt));
    for (int i = 0; i < steps; ++i) {
      t += dt;
      device_us += static_cast<std::uint32_t>(std::lround(dt * 1e6));
      if (streaming) {
        state(next_state);
      } else {
        pump();
      }
    }
  }
  // The controller commands torque_nm every millisecond for `ms` milliseconds.
  void command(double torque_nm, int ms) {
    for (int i = 0; i < ms; ++i) {
      core.onCommand(torque_nm, t);
      run(0.001);
    }
  }
  // With auto_enable: a controller appears (a zero command), the driver sends Enable by itself
  // and the device accepts it.
  void autoEnable() {
    core.onCommand(0.0, t);
    run(0.003);
    const Frame* e = lastSent(FrameType::kEnable);
    ASSERT_NE(e, nullptr) << "auto_enable sent no Enable";
    device_status |= status::kEnabled;
    ack(e->seq, FrameType::kEnable);
  }
  // Connect and enable (the device accepts).
  void enable() {
    run(0.003);
    std::string why;
    const std::uint32_t id = core.requestEnable(t, &why);
    ASSERT_NE(id, 0u) << why;
    pump();
    const Frame* e = lastSent(FrameType::kEnable);
    ASSERT_NE(e, nullptr);
    device_status |= status::kEnabled;
    ack(e->seq, FrameType::kEnable);
    ASSERT_EQ(core.requestStatus(id).outcome, RequestOutcome::kSucceeded);
    run(0.002);
    ASSERT_EQ(core.state(), DriverState::kEnabled);
  }
  const Frame* lastSent(FrameType type) const {
    for (auto it = sent.rbegin(); it != sent.rend(); ++it) {
      if (it->second.type() == type) return &it->second;
    }
    return nullptr;
  }
  int countSent(FrameType type, double since = -1.0) const {
    int n = 0;
    for (const auto& s : sent) {
      if (s.first >= since && s.second.type() == type) ++n;
    }
    return n;
  }
  // The current of the last TorqueCommand sent.
  int lastCurrent() const {
    const Frame* f = lastSent(FrameType::kTorqueCommand);
    return f == nullptr ? std::numeric_limits<int>::min()
                        : std::get<TorqueCommand>(f->payload).current_ma;
  }

  DriverCore core;
  double t = 0.0;
  std::uint32_t device_us = 1000;
  std::uint16_t device_status = 0;
  bool streaming = true;
  StateFrame next_state;
  protocol::Encoder device_encoder{100};
  protocol::Decoder host_rx{protocol::Direction::kHostToDevice};
  std::vector<std::pair<double, Frame>> sent;
  std::vector<JointSample> samples;
  std::uint16_t last_host_seq = 0;
  bool have_host_seq = false;
};

DriverConfig defaultConfig() { return DriverConfig(); }

TEST(DriverCore, CountsToRadiansWithGearResolutionAndCalibration) {
  DriverConfig c;
  c.calibration.counts_at_pose = {{500, -10, 20}};
  c.calibration.pose_rad = {{0.0, -0.0349, -0.0349}};
  c.signs = {{1, 1, -1}};
  Harness h(c);
  h.next_state.motor_counts = 500 + 25000;      // a quarter hip turn: 10000 x 10 / 4
  h.next_state.inner_knee_counts = -10 + 1000;  // a quarter knee turn
  h.next_state.outer_knee_counts = 20 + 1000;   // counted backward
  h.run(0.002);
  ASSERT_FALSE(h.samples.empty());
  const JointSample& s = h.samples.back();
  EXPECT_NEAR(s.position_rad[kHip], kPi / 2, 1e-12);
  EXPECT_NEAR(s.position_rad[kInnerKnee], kPi / 2 - 0.0349, 1e-12);
  EXPECT_NEAR(s.position_rad[kOuterKnee], -kPi / 2 - 0.0349, 1e-12);
  // One count: 2 pi / 100000 at the hip, 2 pi / 4000 at a knee.
  EXPECT_NEAR(h.core.jointAngle(kHip, 501) - h.core.jointAngle(kHip, 500), 2 * kPi / 1e5, 1e-15);
  EXPECT_NEAR(h.core.jointAngle(kInnerKnee, 1) - h.core.jointAngle(kInnerKnee, 0), 2 * kPi / 4000,
              1e-15);
  // Counts wrap as two's complement: only differences matter.
  EXPECT_NEAR(h.core.jointAngle(kHip, std::numeric_limits<std::int32_t>::min()) -
                  h.core.jointAngle(kHip, std::numeric_limits<std::int32_t>::max()),
              2 * kPi / 1e5, 1e-9);
}

TEST(DriverCore, VelocityIsAFilteredDifferenceOnTheDeviceClock) {
  DriverConfig c;
  c.velocity_cutoff_hz = 50.0;
  Harness h(c);
  // The hip turns at 1 rad/s: 100000 / (2 pi) counts per second.
  const double counts_per_s = 1e5 / (2 * kPi);
  for (int i = 0; i < 300; ++i) {
    h.t += kTick;
    h.device_us += 1000;
    h.next_state.motor_counts = static_cast<std::int32_t>(std::lround(counts_per_s * i * kTick));
    h.state(h.next_state);
  }
  const JointSample& s = h.samples.back();
  EXPECT_NEAR(s.velocity_radps[kHip], 1.0, 0.02);
  EXPECT_NEAR(s.velocity_radps[kInnerKnee], 0.0, 1e-12);
  // A step of counts: the filter spreads it (first-order, tau = 1/(2 pi 50) s).
  const double before = h.samples.back().velocity_radps[kHip];
  h.t += kTick;
  h.device_us += 1000;
  h.next_state.motor_counts += 10000;  // 0.628 rad in one ms
  h.state(h.next_state);
  const double jump = h.samples.back().velocity_radps[kHip] - before;
  const double tau = 1.0 / (2 * kPi * 50.0);
  EXPECT_NEAR(jump, (0.6283185 / kTick - before) * kTick / (kTick + tau), 1e-3);
}

TEST(DriverCore, TorqueToCurrentByTorqueConstantAndGear) {
  Harness h;
  // 3 mN m at the hip per mA with Kt = 0.30 N m/A and the 1:10 gear.
  EXPECT_EQ(h.core.currentForTorque(-4.5), -1500);
  EXPECT_EQ(h.core.currentForTorque(0.003), 1);
  EXPECT_NEAR(h.core.torqueForCurrent(1000), 3.0, 1e-12);
  DriverConfig c;
  c.current_sign = -1;
  DriverCore reversed(c);
  EXPECT_EQ(reversed.currentForTorque(3.0), -1000);
}

TEST(DriverCore, DisconnectedUntilTheFirstStateFrame) {
  DriverCore core{DriverConfig()};
  EXPECT_EQ(core.state(), DriverState::kDisconnected);
  std::uint8_t buf[DriverCore::kPollBufferSize];
  EXPECT_EQ(core.poll(0.0, buf, sizeof(buf)), 0u);  // port closed: nothing to send
  core.onPortOpened(0.0);
  EXPECT_EQ(core.state(), DriverState::kDisconnected);
  const std::size_t n = core.poll(0.0, buf, sizeof(buf));
  ASSERT_GT(n, 1u);
  EXPECT_EQ(buf[0], protocol::kDelimiter);  // protocol.md 2.4: a 0x00 right after opening
  Harness h;
  h.run(0.001);
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);
}

TEST(DriverCore, HeartbeatWhileDisabledAtLeastEvery10Ms) {
  Harness h;
  h.run(0.2);
  EXPECT_EQ(h.countSent(FrameType::kTorqueCommand), 0);
  double last = 0.0;
  double longest = 0.0;
  for (const auto& s : h.sent) {
    longest = std::max(longest, s.first - last);
    last = s.first;
  }
  EXPECT_LE(longest, kMaxHeartbeatPeriodS);
  EXPECT_GE(h.countSent(FrameType::kHeartbeat), 30);
}

TEST(DriverCore, EnableIsResentWithoutAckWithin50Ms) {
  Harness h;
  h.run(0.003);
  std::string why;
  const std::uint32_t id = h.core.requestEnable(h.t, &why);
  ASSERT_NE(id, 0u) << why;
  const double start = h.t;
  h.run(0.160);  // no Ack
  std::vector<double> sends;
  for (const auto& s : h.sent) {
    if (s.second.type() == FrameType::kEnable) sends.push_back(s.first - start);
  }
  ASSERT_GE(sends.size(), 4u);
  for (std::size_t i = 1; i < sends.size(); ++i) {
    EXPECT_NEAR(sends[i] - sends[i - 1], kDefaultAckTimeoutS, kTick + 1e-9);
  }
  EXPECT_EQ(h.core.requestStatus(id).outcome, RequestOutcome::kPending);
  // The Ack of any of its sends completes it.
  h.device_status |= status::kEnabled;
  h.ack(h.lastSent(FrameType::kEnable)->seq, FrameType::kEnable);
  EXPECT_EQ(h.core.requestStatus(id).outcome, RequestOutcome::kSucceeded);
}

TEST(DriverCore, EnableAcceptedEntersEnabledAndSendsTorque) {
  Harness h;
  h.enable();
  h.command(1.5, 5);  // 1.5 N m ramps up at 0.5 N m per ms
  EXPECT_EQ(h.lastCurrent(), 500);
}

TEST(DriverCore, EnableRefusedByTheDeviceSaysWhy) {
  Harness h;
  h.run(0.003);
  std::string why;
  const std::uint32_t id = h.core.requestEnable(h.t, &why);
  h.pump();
  h.ack(h.lastSent(FrameType::kEnable)->seq, FrameType::kEnable, AckResult::kRejectedFault);
  const RequestStatus st = h.core.requestStatus(id);
  EXPECT_EQ(st.outcome, RequestOutcome::kFailed);
  EXPECT_NE(st.message.find("fault"), std::string::npos) << st.message;
  EXPECT_EQ(h.core.counters().enables_rejected, 1u);
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);
}

TEST(DriverCore, EnableGivesUpAfterItsAttempts) {
  DriverConfig c;
  c.request_attempts = 3;
  Harness h(c);
  h.run(0.003);
  std::string why;
  const std::uint32_t id = h.core.requestEnable(h.t, &why);
  h.run(0.3);
  EXPECT_EQ(h.countSent(FrameType::kEnable), 3);
  EXPECT_EQ(h.core.requestStatus(id).outcome, RequestOutcome::kFailed);
  EXPECT_NE(h.core.requestStatus(id).message.find("no Ack"), std::string::npos);
}

TEST(DriverCore, DisableIsResentUntilAcked) {
  Harness h;
  h.enable();
  const std::uint32_t id = h.core.requestDisable(h.t);
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);  // torque zero at once
  h.run(0.120);  // the device neither acks nor disables
  EXPECT_GE(h.countSent(FrameType::kDisable), 3);
  EXPECT_EQ(h.lastCurrent(), 0);
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);
  h.run(0.002);  // the State shows it disabled: done even without the Ack
  EXPECT_EQ(h.core.requestStatus(id).outcome, RequestOutcome::kSucceeded);
}

TEST(DriverCore, CommandIsForwardedAtOnce) {
  DriverConfig c;
  c.max_torque_rate_nm_per_s = 1e6;  // no ramp here
  Harness h(c);
  h.enable();
  const std::size_t before = h.sent.size();
  h.t += 0.0003;  // the controller's answer, 0.3 ms after the State
  h.core.onCommand(0.3, h.t);
  h.pump();  // no State frame in between
  ASSERT_EQ(h.sent.size(), before + 1);
  EXPECT_EQ(h.lastCurrent(), 100);
  // Every command goes out, even when it repeats the last value.
  h.core.onCommand(0.3, h.t);
  h.pump();
  EXPECT_EQ(h.sent.size(), before + 2);
}

TEST(DriverCore, CommandTimeoutZeroesTorqueBefore20Ms) {
  Harness h;
  h.enable();
  const double t_cmd = h.t;
  h.core.onCommand(2.0, t_cmd);
  h.run(0.030, 0.0001);  // fine steps: the exact instant of the zero
  double zero_at = -1.0;
  for (const auto& s : h.sent) {
    if (s.first > t_cmd && s.second.type() == FrameType::kTorqueCommand &&
        std::get<TorqueCommand>(s.second.payload).current_ma == 0) {
      zero_at = s.first - t_cmd;
      break;
    }
  }
  ASSERT_GT(zero_at, 0.0);
  EXPECT_LE(zero_at, kDefaultCommandTimeoutS - kCommandLinkMarginS + 2e-4);
  EXPECT_GE(zero_at, kDefaultCommandTimeoutS - kCommandLinkMarginS - 2e-4);
  EXPECT_EQ(h.core.counters().command_timeouts, 1u);
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);  // it holds zero, still enabled
  EXPECT_FALSE(h.core.snapshot(h.t).command_fresh);
  // Zero is kept alive by TorqueCommand 0, never by heartbeats.
  h.run(0.05);
  EXPECT_EQ(h.lastCurrent(), 0);
  EXPECT_EQ(h.countSent(FrameType::kHeartbeat, t_cmd), 0);
  EXPECT_EQ(h.core.counters().command_timeouts, 1u);  // one episode
}

TEST(DriverCore, NanCommandGivesZeroAndIsCounted) {
  Harness h;
  h.enable();
  h.command(3.0, 10);
  ASSERT_NE(h.lastCurrent(), 0);
  h.core.onCommand(std::numeric_limits<double>::quiet_NaN(), h.t);
  h.pump();
  EXPECT_EQ(h.lastCurrent(), 0);  // at once, not ramped
  h.core.onCommand(std::numeric_limits<double>::infinity(), h.t);
  h.pump();
  EXPECT_EQ(h.lastCurrent(), 0);
  EXPECT_EQ(h.core.counters().commands_nan, 2u);
}

TEST(DriverCore, OutOfRangeCommandGivesZeroAndIsCounted) {
  Harness h;
  h.enable();
  h.command(3.0, 10);
  ASSERT_NE(h.lastCurrent(), 0);
  h.core.onCommand(kDefaultRejectTorqueNm * 1.01, h.t);
  h.pump();
  EXPECT_EQ(h.lastCurrent(), 0);
  EXPECT_EQ(h.core.counters().commands_out_of_range, 1u);
}

TEST(DriverCore, TorqueIsSaturatedAtMaxTorque) {
  DriverConfig c;
  c.max_torque_nm = 3.0;
  Harness h(c);
  h.enable();
  h.command(7.5, 40);
  EXPECT_EQ(h.lastCurrent(), 1000);  // 3 N m
  EXPECT_EQ(h.core.counters().commands_clamped, 40u);
  h.core.onCommand(-7.5, h.t);
  h.run(0.03, 0.0005);
  EXPECT_GE(h.lastCurrent(), -1000);
}

TEST(DriverCore, TorqueRateIsLimited) {
  DriverConfig c;
  c.max_torque_rate_nm_per_s = 100.0;  // 0.1 N m per ms
  Harness h(c);
  h.enable();
  h.core.onCommand(1.0, h.t);
  h.pump();
  int previous = 0;
  for (int i = 0; i < 15; ++i) {  // a step of 1 N m ramps over 10 ms
    const int now = h.lastCurrent();
    EXPECT_LE(now - previous, 34) << "step " << i;  // 0.1 N m = 33.3 mA
    previous = now;
    h.core.onCommand(1.0, h.t);
    h.run(0.001);
  }
  EXPECT_EQ(h.lastCurrent(), 333);
  EXPECT_GT(h.core.counters().commands_rate_limited, 5u);
  // After a pause the ramp still applies (the interval is capped at one period).
  h.core.onCommand(-1.0, h.t + 0.0);
  h.pump();
  EXPECT_GE(h.lastCurrent(), 333 - 34);
}

TEST(DriverCore, SafetyZeroIsNotRamped) {
  DriverConfig c;
  c.max_torque_rate_nm_per_s = 10.0;  // slow ramps
  Harness h(c);
  h.enable();
  h.command(1.0, 200);
  ASSERT_GT(h.lastCurrent(), 300);
  h.run(0.025);  // command timeout: zero in one step despite the slow ramp
  EXPECT_EQ(h.lastCurrent(), 0);
}

TEST(DriverCore, DeviceTimeoutDisconnectsAndZeroes) {
  Harness h;
  h.enable();
  h.core.onCommand(2.0, h.t);
  h.run(0.005);
  h.streaming = false;  // the device goes silent
  h.run(0.019);
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  h.run(0.003);
  EXPECT_EQ(h.core.state(), DriverState::kDisconnected);
  EXPECT_EQ(h.core.counters().device_timeouts, 1u);
  EXPECT_DOUBLE_EQ(h.core.snapshot(h.t).output_torque_nm, 0.0);
  // It comes back: connected but not enabled (the host wants a fresh Enable).
  h.streaming = true;
  h.run(0.005);
  EXPECT_NE(h.core.state(), DriverState::kEnabled);
}

TEST(DriverCore, DeviceFaultZeroesTorqueAndNeedsAnEnable) {
  DriverConfig c;
  c.auto_enable = true;
  Harness h(c);
  h.autoEnable();
  h.core.onCommand(2.0, h.t);
  h.run(0.005);
  ASSERT_EQ(h.core.state(), DriverState::kEnabled);
  // A fault disables the amplifier and latches.
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);
  h.next_state.faults = fault::kAmplifierAlarm;
  h.core.onCommand(2.0, h.t);
  h.run(0.2);
  EXPECT_EQ(h.core.state(), DriverState::kFault);
  EXPECT_EQ(h.core.counters().device_faults, 1u);
  EXPECT_EQ(h.countSent(FrameType::kEnable), 1);  // no automatic re-enable after a fault
  EXPECT_DOUBLE_EQ(h.core.snapshot(h.t).output_torque_nm, 0.0);
  std::string why;
  EXPECT_NE(h.core.requestEnable(h.t, &why), 0u) << why;  // the operator may clear it
}

TEST(DriverCore, AutoEnableRecoversFromAWatchdogTripButNotFromAnEstop) {
  DriverConfig c;
  c.auto_enable = true;
  Harness h(c);
  h.autoEnable();
  h.run(0.002);
  ASSERT_EQ(h.core.state(), DriverState::kEnabled);
  // A hiccup: the device is silent for 30 ms (device timeout) and its watchdog trips.
  h.streaming = false;
  h.run(0.03);
  EXPECT_EQ(h.core.state(), DriverState::kDisconnected);
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);
  h.next_state.faults = fault::kCommandTimeout;
  h.streaming = true;
  for (int i = 0; i < 5; ++i) {
    h.core.onCommand(0.0, h.t);  // the controller is there
    h.run(0.001);
  }
  ASSERT_EQ(h.countSent(FrameType::kEnable), 2);  // re-armed: it clears the watchdog fault
  h.next_state.faults = 0;
  h.device_status |= status::kEnabled;
  h.ack(h.lastSent(FrameType::kEnable)->seq, FrameType::kEnable);
  h.core.onCommand(0.0, h.t);
  h.run(0.002);
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  // A hiccup without a trip: the device is still enabled when it answers again: taken over.
  h.streaming = false;
  h.run(0.025);
  h.streaming = true;
  h.core.onCommand(0.0, h.t);
  h.run(0.001);
  EXPECT_EQ(h.lastSent(FrameType::kEnable)->seq, h.sent.back().second.seq - 0) << "no Enable";
  h.ack(h.lastSent(FrameType::kEnable)->seq, FrameType::kEnable);
  h.core.onCommand(0.0, h.t);
  h.run(0.002);
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  EXPECT_EQ(h.countSent(FrameType::kDisable), 0);
  // The watchdog trips while the device goes on answering (no device timeout): re-armed too.
  const int before = h.countSent(FrameType::kEnable);
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);
  h.next_state.faults = fault::kCommandTimeout;
  h.command(0.0, 5);
  EXPECT_EQ(h.countSent(FrameType::kEnable), before + 1);
  h.next_state.faults = 0;
  h.device_status |= status::kEnabled;
  h.ack(h.lastSent(FrameType::kEnable)->seq, FrameType::kEnable);
  h.core.onCommand(0.0, h.t);
  h.run(0.002);
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  // After the host's e-stop nothing is automatic.
  h.core.estop(h.t);
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);
  std::string why;
  h.core.resetEstop(&why);
  const int enables = h.countSent(FrameType::kEnable);
  h.command(0.0, 50);
  EXPECT_EQ(h.countSent(FrameType::kEnable), enables);
}

TEST(DriverCore, HostEstopDisablesAndBlocksEnableUntilReset) {
  Harness h;
  h.enable();
  h.core.onCommand(2.0, h.t);
  h.run(0.003);
  h.core.estop(h.t);
  h.pump();
  EXPECT_EQ(h.core.state(), DriverState::kEstop);
  EXPECT_NE(h.lastSent(FrameType::kDisable), nullptr);
  EXPECT_EQ(h.lastCurrent(), 0);
  std::string why;
  EXPECT_EQ(h.core.requestEnable(h.t, &why), 0u);
  EXPECT_NE(why.find("reset_estop"), std::string::npos) << why;
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);
  h.run(0.01);
  EXPECT_TRUE(h.core.resetEstop(&why));
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);
  EXPECT_NE(h.core.requestEnable(h.t, &why), 0u) << why;
}

TEST(DriverCore, DeviceEstopCircuitRefusesEnable) {
  Harness h;
  h.device_status |= status::kEstop;
  h.run(0.003);
  EXPECT_EQ(h.core.state(), DriverState::kEstop);
  std::string why;
  EXPECT_EQ(h.core.requestEnable(h.t, &why), 0u);
  EXPECT_NE(why.find("e-stop"), std::string::npos) << why;
}

// Issue: with auto_enable the driver enabled again within a millisecond of the device's e-stop
// release. After any e-stop, torque comes back only by an explicit enable.
TEST(DriverCore, AutoEnableNeverReenablesAfterTheDeviceEstopIsReleased) {
  DriverConfig c;
  c.auto_enable = true;
  Harness h(c);
  h.autoEnable();
  h.command(2.0, 5);
  ASSERT_EQ(h.core.state(), DriverState::kEnabled);
  ASSERT_GT(h.lastCurrent(), 0);
  // The e-stop circuit opens: the device drops its amplifier and reports kEstop.
  h.device_status =
      static_cast<std::uint16_t>((h.device_status | status::kEstop) & ~status::kEnabled);
  h.command(2.0, 20);
  EXPECT_EQ(h.core.state(), DriverState::kEstop);
  // Released: the controller goes on publishing, the device is disabled and healthy.
  h.device_status &= static_cast<std::uint16_t>(~status::kEstop);
  const int enables = h.countSent(FrameType::kEnable);
  const double released = h.t;
  h.command(2.0, 2000);
  EXPECT_EQ(h.countSent(FrameType::kEnable), enables) << "auto_enable enabled after the e-stop";
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);
  EXPECT_TRUE(h.core.snapshot(h.t).enable_required);
  for (const auto& f : h.sent) {  // no torque either: heartbeats only
    if (f.first > released && f.second.type() == FrameType::kTorqueCommand) {
      ADD_FAILURE() << "a TorqueCommand at t = " << f.first;
      break;
    }
  }
  // Nor after a reconnection.
  h.core.onPortOpened(h.t);
  h.command(2.0, 200);
  EXPECT_EQ(h.countSent(FrameType::kEnable), enables);
  // The operator's enable brings torque back.
  std::string why;
  const std::uint32_t id = h.core.requestEnable(h.t, &why);
  ASSERT_NE(id, 0u) << why;
  h.pump();
  ASSERT_EQ(h.countSent(FrameType::kEnable), enables + 1);
  h.device_status |= status::kEnabled;
  h.ack(h.lastSent(FrameType::kEnable)->seq, FrameType::kEnable);
  EXPECT_EQ(h.core.requestStatus(id).outcome, RequestOutcome::kSucceeded);
  h.command(2.0, 10);
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  EXPECT_FALSE(h.core.snapshot(h.t).enable_required);
  EXPECT_GT(h.lastCurrent(), 0);
}

// A command the node refused for its stamp is counted and never applied; it is no sign of the
// controller's life either: the last accepted torque holds until its command timeout, then zero.
TEST(DriverCore, CommandWithARejectedStampIsCountedAndNotApplied) {
  DriverConfig c;
  c.max_torque_rate_nm_per_s = 1e6;  // no ramp here
  Harness h(c);
  h.enable();
  h.command(1.5, 5);
  const double t_last = h.t;  // the last accepted command
  h.core.onCommand(1.5, t_last);
  h.pump();
  const int held = h.lastCurrent();
  ASSERT_EQ(held, 500);
  const std::uint64_t commands = h.core.counters().commands;
  for (int i = 0; i < 30; ++i) {  // only rejected commands from now on, one per 1 ms
    h.core.onCommandStampRejected();
    h.run(0.001);
    const double since = h.t - t_last;
    if (since < kDefaultCommandTimeoutS - kCommandLinkMarginS - 1e-9) {
      ASSERT_EQ(h.lastCurrent(), held) << since;  // the last accepted torque, not a new one
    }
  }
  EXPECT_EQ(h.lastCurrent(), 0);  // the command timeout came, as without any command
  EXPECT_EQ(h.core.counters().command_timeouts, 1u);
  EXPECT_EQ(h.core.counters().commands_bad_stamp, 30u);
  EXPECT_EQ(h.core.counters().commands, commands + 30);
  EXPECT_EQ(h.core.counters().commands_nan, 0u);
  EXPECT_FALSE(h.core.snapshot(h.t).command_fresh);
}

TEST(DriverCore, AutoEnableWhenAControllerIsThereButNeverAgainstTheOperator) {
  DriverConfig c;
  c.auto_enable = true;
  Harness h(c);
  h.run(0.1);
  EXPECT_EQ(h.countSent(FrameType::kEnable), 0);  // no controller yet: no commands
  h.autoEnable();
  h.run(0.002);
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  // The operator disables: auto_enable does not fight it.
  h.core.requestDisable(h.t);
  h.pump();
  h.ack(h.lastSent(FrameType::kDisable)->seq, FrameType::kDisable);
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);
  h.run(0.2);
  EXPECT_EQ(h.countSent(FrameType::kEnable), 1);
  // Nor does a new connection: the operator's disable holds until an enable.
  h.core.onPortOpened(h.t);
  h.core.onCommand(0.0, h.t);
  h.run(0.1);
  EXPECT_EQ(h.countSent(FrameType::kEnable), 1);
}

TEST(DriverCore, CalibrateZeroesWithLegsStraight) {
  DriverConfig c;
  c.calibration.pose_rad = {{0.0, -0.0349, -0.0349}};  // knees on their stoppers
  Harness h(c);
  h.next_state.motor_counts = 12345;
  h.next_state.inner_knee_counts = -777;
  h.next_state.outer_knee_counts = 42;
  h.run(0.003);
  std::string why;
  ASSERT_TRUE(h.core.calibrate(&why)) << why;
  h.run(0.002);
  const JointSample& s = h.samples.back();
  EXPECT_NEAR(s.position_rad[kHip], 0.0, 1e-12);
  EXPECT_NEAR(s.position_rad[kInnerKnee], -0.0349, 1e-12);
  EXPECT_NEAR(s.position_rad[kOuterKnee], -0.0349, 1e-12);
  EXPECT_NEAR(s.velocity_radps[kHip], 0.0, 1e-12);  // the new zero is not a motion
  EXPECT_EQ(h.core.config().calibration.counts_at_pose[kInnerKnee], -777);
}

TEST(DriverCore, CalibrateRefusedWhileEnabledOrWithoutState) {
  DriverCore idle{DriverConfig()};
  std::string why;
  EXPECT_FALSE(idle.calibrate(&why));
  Harness h;
  h.enable();
  EXPECT_FALSE(h.core.calibrate(&why));
  EXPECT_NE(why.find("disable"), std::string::npos) << why;
}

TEST(DriverCore, RoundTripLatencyFromLastCommandSeq) {
  Harness h;
  h.enable();
  // The device reports the host's frames one State later (1 ms) with an age of 100 us.
  for (int i = 0; i < 100; ++i) {
    h.core.onCommand(0.1, h.t);
    h.pump();
    h.run(0.001);
  }
  const LatencyWindow::Summary rtt = h.core.roundTrip().summary();
  ASSERT_GT(rtt.count, 50u);
  EXPECT_NEAR(rtt.p50, 0.001, 1e-6);
  EXPECT_NEAR(h.core.lineTime().summary().p50, 0.0009, 1e-6);
}

TEST(DriverCore, CorruptedAndGarbageBytesAreCountedNotFatal) {
  Harness h;
  h.run(0.01);
  const std::uint8_t garbage[] = {0x12, 0x34, 0x00, 0xFF, 0xFF, 0x01, 0x00, 0x00, 0x05};
  h.core.onBytes(garbage, sizeof(garbage), h.t, [](const JointSample&) {});
  // A State frame with one flipped byte.
  std::uint8_t buf[protocol::kMaxWireFrameSize];
  StateFrame s;
  s.device_time_us = h.device_us;
  const std::size_t n = h.device_encoder.encode(s, buf, sizeof(buf));
  buf[n / 2] ^= 0x10;
  h.core.onBytes(buf, n, h.t, [](const JointSample&) {});
  h.run(0.01);
  EXPECT_GE(h.core.linkStats().rejected(), 2u);
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);
  EXPECT_EQ(h.core.linkStats().dropped_frames, 1u);  // the corrupted frame's seq is a gap
}

TEST(DriverCore, LateStateFramesAreCounted) {
  Harness h;
  h.run(0.05);
  EXPECT_EQ(h.core.counters().late_state_frames, 0u);
  h.streaming = false;
  h.run(0.005);  // 5 periods without a frame, under the device timeout
  h.streaming = true;
  h.run(0.002);
  EXPECT_EQ(h.core.counters().late_state_frames, 1u);
  EXPECT_EQ(h.core.counters().device_timeouts, 0u);
}

TEST(DriverCore, AnAmplifierTheHostDidNotEnableIsDisabled) {
  Harness h;
  h.device_status |= status::kEnabled;  // e.g. left enabled by a driver that crashed
  h.run(0.003);
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);
  EXPECT_NE(h.lastSent(FrameType::kDisable), nullptr);
  h.run(0.01);  // until it is disabled, zero current, never a heartbeat
  EXPECT_EQ(h.lastCurrent(), 0);
  EXPECT_EQ(h.countSent(FrameType::kHeartbeat, 0.0005), 0);
}

TEST(DriverCore, PortClosedMeansDisconnectedAndZero) {
  Harness h;
  h.enable();
  h.core.onCommand(2.0, h.t);
  h.run(0.003);
  h.core.onPortClosed(h.t);
  EXPECT_EQ(h.core.state(), DriverState::kDisconnected);
  EXPECT_DOUBLE_EQ(h.core.snapshot(h.t).output_torque_nm, 0.0);
  std::uint8_t buf[DriverCore::kPollBufferSize];
  EXPECT_EQ(h.core.poll(h.t + 1.0, buf, sizeof(buf)), 0u);
}

TEST(DriverCore, ConfigValidationNamesTheFieldAndRange) {
  DriverConfig c;
  EXPECT_EQ(c.validate(), "");
  c.max_torque_nm = -1.0;
  EXPECT_NE(c.validate().find("max_torque"), std::string::npos);
  c = DriverConfig();
  c.heartbeat_period_s = 0.02;
  EXPECT_NE(c.validate().find("heartbeat_period"), std::string::npos);
  EXPECT_NE(c.validate().find("0.010"), std::string::npos);
  c = DriverConfig();
  c.command_timeout_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(c.validate().find("command_timeout"), std::string::npos);
  c = DriverConfig();
  c.signs[kInnerKnee] = 0;
  EXPECT_NE(c.validate().find("inner_knee"), std::string::npos);
}

}  // namespace
}  // namespace walker_driver
