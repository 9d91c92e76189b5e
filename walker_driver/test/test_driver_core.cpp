// DriverCore without ROS, one TEST per behaviour (the diff_drive_controller habit), on the
// harness of driver_core_harness.h: a fake device, a decoder of what the core sends, a clock the
// test advances. The joints, the link and the torque path here; the operator's side (Enable,
// Disable, e-stops, auto_enable, calibration) in test_driver_core_operator.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "driver_core_harness.h"
#include "walker_driver/driver_core.h"

namespace walker_driver {
namespace {

using protocol::Frame;
using protocol::FrameType;
using protocol::StateFrame;
using protocol::TorqueCommand;
namespace status = protocol::status;

using protocol::kPi;
using test::Harness;
using test::kTick;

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
