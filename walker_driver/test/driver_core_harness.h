// The test harness of DriverCore without ROS (test_driver_core.cpp,
// test_driver_state_machine.cpp): a fake device encodes State and Ack frames, a host-direction
// decoder reads what the core sends, and the clock is a double the test advances.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "walker_driver/driver_core.h"

namespace walker_driver {
namespace test {

using protocol::Ack;
using protocol::AckResult;
using protocol::Frame;
using protocol::FrameType;
using protocol::StateFrame;
using protocol::TorqueCommand;
namespace status = protocol::status;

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

}  // namespace test
}  // namespace walker_driver
