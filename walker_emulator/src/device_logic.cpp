#include "walker_emulator/device_logic.h"

#include <algorithm>

namespace walker_emulator {

using protocol::Ack;
using protocol::AckResult;
using protocol::Frame;
using protocol::FrameType;
namespace status = protocol::status;
namespace fault = protocol::fault;

DeviceLogic::DeviceLogic(const DeviceConfig& config) : config_(config) {}

void DeviceLogic::disable() {
  enabled_ = false;
  applied_ma_ = 0;
  limited_ = false;
}

void DeviceLogic::handle(const Frame& frame, std::uint32_t now_us) {
  ++counters_.frames_accepted;
  command_valid_ = true;
  last_command_seq_ = frame.seq;
  last_rx_us_ = now_us;
  switch (frame.type()) {
    case FrameType::kTorqueCommand: {
      ++counters_.torque_commands;
      last_feed_us_ = now_us;
      if (enabled_) {
        const std::int16_t ma = std::get<protocol::TorqueCommand>(frame.payload).current_ma;
        const std::int16_t limit = config_.current_limit_ma;
        applied_ma_ = std::clamp<std::int16_t>(ma, static_cast<std::int16_t>(-limit), limit);
        limited_ = applied_ma_ != ma;
      }
      break;
    }
    case FrameType::kEnable: {
      ++counters_.enables;
      last_feed_us_ = now_us;
      faults_ &= fault_causes_;  // latched faults whose cause is gone are cleared
      AckResult result = AckResult::kAccepted;
      if (faults_ != 0) {
        result = AckResult::kRejectedFault;
      } else if (estop_) {
        result = AckResult::kRejectedEstop;
      } else if (!enabled_) {
        enabled_ = true;
        applied_ma_ = 0;  // a torque applies only from the next TorqueCommand
        limited_ = false;
      }
      queueAck(frame.seq, FrameType::kEnable, result);
      break;
    }
    case FrameType::kDisable:
      ++counters_.disables;
      disable();
      queueAck(frame.seq, FrameType::kDisable, AckResult::kAccepted);
      break;
    case FrameType::kHeartbeat:
      ++counters_.heartbeats;
      last_feed_us_ = now_us;
      break;
    default:
      break;  // device -> host types never get here (the decoder rejects them)
  }
}

void DeviceLogic::queueAck(std::uint16_t acked_seq, FrameType type, AckResult result) {
  if (ack_count_ == acks_.size()) {
    return;  // the host floods us: it re-sends anyway
  }
  acks_[ack_count_++] =
      Ack{acked_seq, static_cast<std::uint8_t>(type), static_cast<std::uint8_t>(result)};
}

void DeviceLogic::tick(std::uint32_t now_us) {
  if (enabled_ && now_us - last_feed_us_ > config_.watchdog_timeout_us) {
    disable();
    faults_ |= fault::kCommandTimeout;
    ++counters_.watchdog_trips;
  }
}

std::size_t DeviceLogic::takeAcks(std::uint8_t* out, std::size_t capacity) {
  std::size_t n = 0;
  if (ack_count_ > 0 && leading_delimiter_ && capacity > 0) {
    out[n++] = protocol::kDelimiter;
    leading_delimiter_ = false;
  }
  std::size_t taken = 0;
  for (; taken < ack_count_; ++taken) {
    const std::size_t k = encoder_.encode(acks_[taken], out + n, capacity - n);
    if (k == 0) {
      break;
    }
    n += k;
    ++counters_.acks_sent;
  }
  std::move(acks_.begin() + static_cast<std::ptrdiff_t>(taken),
            acks_.begin() + static_cast<std::ptrdiff_t>(ack_count_), acks_.begin());
  ack_count_ -= taken;
  return n;
}

std::uint16_t DeviceLogic::status() const {
  std::uint16_t s = 0;
  if (enabled_) s |= status::kEnabled;
  if (estop_) s |= status::kEstop;
  if (faults_ != 0) s |= status::kFault;
  if (command_valid_) s |= status::kCommandValid;
  if (enabled_ && limited_) s |= status::kCurrentLimited;
  return s;
}

std::size_t DeviceLogic::makeState(std::uint32_t now_us, const DeviceSample& sample,
                                   std::uint8_t* out, std::size_t capacity) {
  std::size_t n = 0;
  if (leading_delimiter_ && capacity > 0) {
    out[n++] = protocol::kDelimiter;
    leading_delimiter_ = false;
  }
  protocol::StateFrame s;
  s.device_time_us = now_us;
  s.motor_counts = sample.motor_counts;
  s.inner_knee_counts = sample.inner_knee_counts;
  s.outer_knee_counts = sample.outer_knee_counts;
  s.motor_current_ma = sample.motor_current_ma;
  s.applied_current_ma = appliedCurrentMa();
  s.status = status();
  s.faults = faults_;
  s.last_command_seq = command_valid_ ? last_command_seq_ : 0;
  const std::uint32_t age = now_us - last_rx_us_;
  s.last_command_age_us =
      command_valid_ ? static_cast<std::uint16_t>(std::min<std::uint32_t>(age, 0xFFFF)) : 0xFFFF;
  s.rx_error_count = static_cast<std::uint16_t>(decoder_.stats().rejected());
  const std::size_t k = encoder_.encode(s, out + n, capacity - n);
  if (k > 0) {
    ++counters_.states_sent;
  }
  return k == 0 ? n : n + k;
}

void DeviceLogic::onLinkReset() {
  decoder_.reset();
  leading_delimiter_ = true;
}

void DeviceLogic::setEstop(bool open) {
  estop_ = open;
  if (open) {
    disable();
  }
}

void DeviceLogic::setFaultCause(std::uint16_t fault_bits, bool present) {
  if (present) {
    fault_causes_ |= fault_bits;
    faults_ |= fault_bits;
    disable();
  } else {
    fault_causes_ &= static_cast<std::uint16_t>(~fault_bits);
  }
}

}  // namespace walker_emulator
