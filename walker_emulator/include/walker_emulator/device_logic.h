// The device's side of the link protocol without ROS (what the robot's microcontroller
// firmware does, walker_driver's doc/protocol.md): accepts the host's frames, answers Enable and
// Disable with Acks, keeps the enable/fault/e-stop state, clamps the current to its limit, runs the
// 20 ms watchdog, and builds the State frames. The emulator (walker_emulator) and the driver's
// latency benchmark (bench/driver_latency_bench.cpp) use it as their device; it is also a reference
// for the firmware's author. The protocol itself (frames, COBS, CRC, the decoder) is
// walker_driver's. Time is the device's free-running microsecond clock (wraps at 2^32). Not
// thread-safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "walker_driver/protocol.h"

namespace walker_emulator {

namespace protocol = walker_driver::protocol;

struct DeviceConfig {
  std::int16_t current_limit_ma = 3000;  // the amplifier's peak current (a 100 W servo)
  std::uint32_t watchdog_timeout_us = protocol::kDeviceWatchdogTimeoutUs;  // 20 ms
};

struct DeviceCounters {
  std::uint64_t frames_accepted = 0;
  std::uint64_t torque_commands = 0;
  std::uint64_t enables = 0;
  std::uint64_t disables = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t watchdog_trips = 0;
  std::uint64_t acks_sent = 0;
  std::uint64_t states_sent = 0;
};

// What the device samples for one State frame.
struct DeviceSample {
  std::int32_t motor_counts = 0;
  std::int32_t inner_knee_counts = 0;
  std::int32_t outer_knee_counts = 0;
  std::int16_t motor_current_ma = 0;  // measured
};

class DeviceLogic {
 public:
  explicit DeviceLogic(const DeviceConfig& config = DeviceConfig());

  // Host bytes received at now_us; on_frame(const protocol::Frame&) sees each accepted frame
  // after the device acted on it. Returns the frames accepted.
  template <typename Handler>
  std::size_t onBytes(const std::uint8_t* data, std::size_t size, std::uint32_t now_us,
                      Handler&& on_frame) {
    return decoder_.feed(data, size, [&](const protocol::Frame& frame) {
      handle(frame, now_us);
      on_frame(frame);
    });
  }
  std::size_t onBytes(const std::uint8_t* data, std::size_t size, std::uint32_t now_us) {
    return onBytes(data, size, now_us, [](const protocol::Frame&) {});
  }

  // The watchdog (call at least every 1 ms): zero current, disabled, command_timeout latched
  // when enabled and no TorqueCommand/Heartbeat/Enable came within the timeout.
  void tick(std::uint32_t now_us);

  // Wire bytes of the Acks due (send them before the next State). Returns the size.
  static constexpr std::size_t kAckQueue = 8;
  std::size_t takeAcks(std::uint8_t* out, std::size_t capacity);
  // Wire bytes of the State frame sampled at now_us. Returns the size (<= kMaxWireFrameSize+1).
  std::size_t makeState(std::uint32_t now_us, const DeviceSample& sample, std::uint8_t* out,
                        std::size_t capacity);

  // The host (re)opened the line: drop a partial frame, forget its sequence, and lead the next
  // frame with a 0x00 (protocol.md 2.4).
  void onLinkReset();

  // The hardware e-stop circuit: open disables at once and refuses Enable.
  void setEstop(bool open);
  // A fault cause appears (latched at once, current zero) or goes away (cleared by an Enable).
  void setFaultCause(std::uint16_t fault_bits, bool present);

  bool enabled() const { return enabled_; }
  std::int16_t appliedCurrentMa() const { return enabled_ ? applied_ma_ : 0; }
  std::uint16_t status() const;
  std::uint16_t faults() const { return faults_; }
  bool estop() const { return estop_; }
  bool commandValid() const { return command_valid_; }
  std::uint16_t lastCommandSeq() const { return last_command_seq_; }
  std::uint32_t lastCommandRxUs() const { return last_rx_us_; }
  const DeviceCounters& counters() const { return counters_; }
  const protocol::DecoderStats& rxStats() const { return decoder_.stats(); }
  const DeviceConfig& config() const { return config_; }

 private:
  void handle(const protocol::Frame& frame, std::uint32_t now_us);
  void queueAck(std::uint16_t acked_seq, protocol::FrameType type, protocol::AckResult result);
  void disable();

  DeviceConfig config_;
  protocol::Decoder decoder_{protocol::Direction::kHostToDevice};
  protocol::Encoder encoder_;
  bool enabled_ = false;
  bool estop_ = false;
  bool limited_ = false;
  std::int16_t applied_ma_ = 0;
  std::uint16_t faults_ = 0;
  std::uint16_t fault_causes_ = 0;  // present now
  bool command_valid_ = false;
  std::uint16_t last_command_seq_ = 0;
  std::uint32_t last_rx_us_ = 0;    // any accepted frame (last_command_age_us)
  std::uint32_t last_feed_us_ = 0;  // the watchdog's last feed
  bool leading_delimiter_ = true;   // a 0x00 after boot
  std::array<protocol::Ack, kAckQueue> acks_{};
  std::size_t ack_count_ = 0;
  DeviceCounters counters_;
};

}  // namespace walker_emulator
