// DriverCore's operator side without ROS, one TEST per behaviour (the diff_drive_controller
// habit), on the harness of driver_core_harness.h: Enable and Disable with their re-sending and
// outcomes, device faults, the host's and the device's e-stop, auto_enable, calibration.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "driver_core_harness.h"
#include "walker_driver/driver_core.h"

namespace walker_driver {
namespace {

using protocol::AckResult;
using protocol::FrameType;
namespace status = protocol::status;
namespace fault = protocol::fault;

using test::Harness;
using test::kTick;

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

// Issue: an Enable the device had not answered when its e-stop circuit opened was re-sent until
// the release and then accepted: torque came back without a new ~enable. The e-stop ends the
// request, and an amplifier the device enables anyway is disabled again.
TEST(DriverCore, AnEnablePendingWhenTheDeviceEstopOpensBringsNoTorqueAfterItsRelease) {
  Harness h;
  h.run(0.003);
  std::string why;
  const std::uint32_t id = h.core.requestEnable(h.t, &why);
  ASSERT_NE(id, 0u) << why;
  h.pump();
  ASSERT_NE(h.lastSent(FrameType::kEnable), nullptr);
  // No Ack (lost): the e-stop circuit opens.
  h.device_status |= status::kEstop;
  h.run(0.01);
  EXPECT_EQ(h.core.state(), DriverState::kEstop);
  EXPECT_EQ(h.core.requestStatus(id).outcome, RequestOutcome::kFailed);
  EXPECT_NE(h.core.requestStatus(id).message.find("e-stop"), std::string::npos)
      << h.core.requestStatus(id).message;
  const int enables = h.countSent(FrameType::kEnable);
  // Released: nothing re-sends the Enable.
  h.device_status &= static_cast<std::uint16_t>(~status::kEstop);
  const double released = h.t;
  h.command(2.0, 500);
  EXPECT_EQ(h.countSent(FrameType::kEnable), enables);
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);
  EXPECT_TRUE(h.core.snapshot(h.t).enable_required);
  // A device that enables on an Enable it had queued: the driver disables it, no torque.
  h.device_status |= status::kEnabled;
  h.ack(h.lastSent(FrameType::kEnable)->seq, FrameType::kEnable);
  h.command(2.0, 100);
  EXPECT_GT(h.countSent(FrameType::kDisable, released), 0);
  EXPECT_NE(h.core.state(), DriverState::kEnabled);
  for (const auto& f : h.sent) {  // an amplifier that is on gets zero current, never the command
    if (f.first > released && f.second.type() == FrameType::kTorqueCommand &&
        std::get<protocol::TorqueCommand>(f.second.payload).current_ma != 0) {
      ADD_FAILURE() << "a TorqueCommand of current at t = " << f.first;
      break;
    }
  }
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

}  // namespace
}  // namespace walker_driver
