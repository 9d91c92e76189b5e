// DeviceLogic (the device side of protocol.md, the emulator's firmware), one TEST per rule.
#include <gtest/gtest.h>

#include <vector>

#include "walker_emulator/device_logic.h"

namespace walker_emulator {
namespace {

using protocol::Ack;
using protocol::Frame;
using protocol::FrameType;
using protocol::StateFrame;
namespace status = protocol::status;
namespace fault = protocol::fault;

class Device {
 public:
  explicit Device(const DeviceConfig& c = DeviceConfig()) : dev(c) {}
  void send(const protocol::Payload& p, std::uint32_t now_us) {
    std::uint8_t buf[protocol::kMaxWireFrameSize];
    const std::size_t n = host.encode(p, buf, sizeof(buf));
    dev.onBytes(buf, n, now_us);
    std::uint8_t out[DeviceLogic::kAckQueue * protocol::kMaxWireFrameSize + 1];
    const std::size_t k = dev.takeAcks(out, sizeof(out));
    rx.feed(out, k, [this](const Frame& f) { acks.push_back(std::get<Ack>(f.payload)); });
  }
  StateFrame state(std::uint32_t now_us) {
    std::uint8_t out[2 * protocol::kMaxWireFrameSize];
    const std::size_t n = dev.makeState(now_us, DeviceSample{1, 2, 3, 4}, out, sizeof(out));
    StateFrame s;
    rx.feed(out, n, [&s](const Frame& f) { s = std::get<StateFrame>(f.payload); });
    return s;
  }
  DeviceLogic dev;
  protocol::Encoder host{7};
  protocol::Decoder rx{protocol::Direction::kDeviceToHost};
  std::vector<Ack> acks;
};

TEST(DeviceLogic, DisabledAtBootAndTorqueIgnoredUntilEnabled) {
  Device d;
  EXPECT_FALSE(d.dev.enabled());
  d.send(protocol::TorqueCommand{500}, 100);
  EXPECT_EQ(d.dev.appliedCurrentMa(), 0);
  const StateFrame s = d.state(200);
  EXPECT_EQ(s.applied_current_ma, 0);
  EXPECT_TRUE(s.status & status::kCommandValid);  // accepted all the same
  EXPECT_EQ(s.last_command_seq, 7);
  EXPECT_EQ(s.last_command_age_us, 100);
}

TEST(DeviceLogic, EnableIsAckedAndStartsFromZeroCurrent) {
  Device d;
  d.send(protocol::Enable{}, 0);
  ASSERT_EQ(d.acks.size(), 1u);
  EXPECT_EQ(d.acks[0].acked_seq, 7);
  EXPECT_EQ(d.acks[0].acked_type, 0x02);
  EXPECT_EQ(d.acks[0].result, 0);
  EXPECT_TRUE(d.dev.enabled());
  EXPECT_EQ(d.dev.appliedCurrentMa(), 0);
  d.send(protocol::TorqueCommand{-1200}, 500);
  EXPECT_EQ(d.dev.appliedCurrentMa(), -1200);
}

TEST(DeviceLogic, CurrentIsClampedToTheLimitAndFlagged) {
  DeviceConfig c;
  c.current_limit_ma = 1000;
  Device d(c);
  d.send(protocol::Enable{}, 0);
  d.send(protocol::TorqueCommand{2500}, 10);
  EXPECT_EQ(d.dev.appliedCurrentMa(), 1000);
  EXPECT_TRUE(d.state(20).status & status::kCurrentLimited);
}

TEST(DeviceLogic, WatchdogZeroesAfter20MsAndLatchesAFault) {
  Device d;
  d.send(protocol::Enable{}, 0);
  d.send(protocol::TorqueCommand{800}, 1000);
  d.dev.tick(21000);
  EXPECT_TRUE(d.dev.enabled());  // 20 ms since the last command: not yet
  d.dev.tick(21001);
  EXPECT_FALSE(d.dev.enabled());
  EXPECT_EQ(d.dev.appliedCurrentMa(), 0);
  EXPECT_EQ(d.dev.faults(), fault::kCommandTimeout);
  EXPECT_EQ(d.dev.counters().watchdog_trips, 1u);
  // Only an Enable brings it back; it clears the fault whose cause is gone.
  d.send(protocol::Enable{}, 30000);
  EXPECT_TRUE(d.dev.enabled());
  EXPECT_EQ(d.dev.faults(), 0);
}

TEST(DeviceLogic, HeartbeatFeedsTheWatchdogAndKeepsTheCurrent) {
  Device d;
  d.send(protocol::Enable{}, 0);
  d.send(protocol::TorqueCommand{300}, 0);
  for (std::uint32_t t = 10000; t < 100000; t += 10000) {
    d.send(protocol::Heartbeat{}, t);
    d.dev.tick(t + 5000);
  }
  EXPECT_TRUE(d.dev.enabled());
  EXPECT_EQ(d.dev.appliedCurrentMa(), 300);
}

TEST(DeviceLogic, CorruptedFramesDoNotFeedTheWatchdogAndAreCounted) {
  Device d;
  d.send(protocol::Enable{}, 0);
  std::uint8_t buf[protocol::kMaxWireFrameSize];
  const std::size_t n = d.host.encode(protocol::Heartbeat{}, buf, sizeof(buf));
  buf[2] ^= 0x40;
  d.dev.onBytes(buf, n, 15000);
  d.dev.tick(20500);
  EXPECT_FALSE(d.dev.enabled());
  EXPECT_EQ(d.state(21000).rx_error_count, 1);
}

TEST(DeviceLogic, EnableRefusedWhileAFaultCauseOrTheEstopRemains) {
  Device d;
  d.dev.setFaultCause(fault::kAmplifierAlarm, true);
  d.send(protocol::Enable{}, 0);
  ASSERT_EQ(d.acks.size(), 1u);
  EXPECT_EQ(d.acks[0].result, 1);
  d.dev.setFaultCause(fault::kAmplifierAlarm, false);
  d.dev.setEstop(true);
  d.send(protocol::Enable{}, 10);
  EXPECT_EQ(d.acks[1].result, 2);
  EXPECT_TRUE(d.state(20).status & status::kEstop);
  d.dev.setEstop(false);
  d.send(protocol::Enable{}, 30);
  EXPECT_EQ(d.acks[2].result, 0);
  EXPECT_TRUE(d.dev.enabled());
}

TEST(DeviceLogic, DisableIsAlwaysAcceptedAndZeroes) {
  Device d;
  d.send(protocol::Enable{}, 0);
  d.send(protocol::TorqueCommand{900}, 10);
  d.send(protocol::Disable{}, 20);
  EXPECT_FALSE(d.dev.enabled());
  EXPECT_EQ(d.dev.appliedCurrentMa(), 0);
  EXPECT_EQ(d.acks.back().acked_type, 0x03);
  EXPECT_EQ(d.acks.back().result, 0);
}

TEST(DeviceLogic, StateFramesCarryTheSampleAndLeadWithADelimiter) {
  DeviceLogic dev;
  std::uint8_t out[2 * protocol::kMaxWireFrameSize];
  const std::size_t n = dev.makeState(42, DeviceSample{-5, 6, 7, -8}, out, sizeof(out));
  ASSERT_GT(n, 2u);
  EXPECT_EQ(out[0], 0x00);  // protocol.md 2.4: a 0x00 after boot
  protocol::Decoder rx(protocol::Direction::kDeviceToHost);
  StateFrame s;
  rx.feed(out, n, [&s](const Frame& f) { s = std::get<StateFrame>(f.payload); });
  EXPECT_EQ(s.device_time_us, 42u);
  EXPECT_EQ(s.motor_counts, -5);
  EXPECT_EQ(s.outer_knee_counts, 7);
  EXPECT_EQ(s.motor_current_ma, -8);
  EXPECT_EQ(s.last_command_age_us, 0xFFFF);  // before the first host frame
  const std::size_t m = dev.makeState(43, DeviceSample{}, out, sizeof(out));
  EXPECT_NE(out[0], 0x00);
  EXPECT_EQ(out[m - 1], 0x00);
}

}  // namespace
}  // namespace walker_emulator
