#include "walker_driver/driver_core.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace walker_driver {

using protocol::Ack;
using protocol::AckResult;
using protocol::Disable;
using protocol::Enable;
using protocol::Frame;
using protocol::FrameType;
using protocol::Heartbeat;
using protocol::StateFrame;
using protocol::TorqueCommand;
namespace status = protocol::status;

namespace {

using protocol::kPi;

// Finite and in [lo, hi] (open ends where asked).
bool inRange(double x, double lo, double hi, bool lo_open = false, bool hi_open = false) {
  if (!std::isfinite(x)) {
    return false;
  }
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string rangeError(const char* field, double value, const char* range, const char* unit) {
  std::ostringstream s;
  s << field << " = " << value << " is out of range: allowed " << range << " " << unit;
  return s.str();
}

std::int32_t countDifference(std::int32_t a, std::int32_t b) {
  // Two's complement wrap (protocol.md 8): differences are taken modulo 2^32.
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}

}  // namespace

const char* stateName(DriverState state) {
  switch (state) {
    case DriverState::kDisconnected:
      return "disconnected";
    case DriverState::kConnectedDisabled:
      return "connected, disabled";
    case DriverState::kEnabled:
      return "enabled";
    case DriverState::kFault:
      return "fault";
    case DriverState::kEstop:
      return "e-stop";
  }
  return "?";
}

const char* jointName(int joint) {
  switch (joint) {
    case kHip:
      return "hip";
    case kInnerKnee:
      return "inner_knee";
    case kOuterKnee:
      return "outer_knee";
    default:
      return "?";
  }
}

std::string DriverConfig::validate() const {
  if (!inRange(units.knee_counts_per_rev, 0.0, 1e9, true)) {
    return rangeError("knee_counts_per_rev", units.knee_counts_per_rev, "(0, 1e9]", "counts/rev");
  }
  if (!inRange(units.motor_counts_per_rev, 0.0, 1e9, true)) {
    return rangeError("motor_counts_per_rev", units.motor_counts_per_rev, "(0, 1e9]", "counts/rev");
  }
  if (!inRange(units.gear_ratio, 0.0, 1000.0, true)) {
    return rangeError("gear_ratio", units.gear_ratio, "(0, 1000]", "motor turns per hip turn");
  }
  if (!inRange(units.torque_constant_nm_per_a, 0.0, 100.0, true)) {
    return rangeError("torque_constant", units.torque_constant_nm_per_a, "(0, 100]", "N m/A");
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (signs[j] != 1 && signs[j] != -1) {
      return std::string("sign of ") + jointName(j) + " must be +1 or -1";
    }
    if (!std::isfinite(calibration.pose_rad[j])) {
      return std::string("calibration pose of ") + jointName(j) + " is not finite";
    }
  }
  if (current_sign != 1 && current_sign != -1) {
    return "current_sign must be +1 or -1";
  }
  if (!inRange(reject_torque_nm, 0.0, 1000.0, true)) {
    return rangeError("reject_torque", reject_torque_nm, "(0, 1000]", "N m");
  }
  if (!inRange(max_torque_nm, 0.0, reject_torque_nm, true)) {
    std::ostringstream range;
    range << "(0, reject_torque = " << reject_torque_nm << "]";
    return rangeError("max_torque", max_torque_nm, range.str().c_str(), "N m");
  }
  if (!inRange(max_torque_rate_nm_per_s, 0.0, 1e6, true)) {
    return rangeError("max_torque_rate", max_torque_rate_nm_per_s, "(0, 1e6]", "N m/s");
  }
  if (!inRange(command_timeout_s, kCommandLinkMarginS, 1.0, true)) {
    return rangeError("command_timeout", command_timeout_s, "(0.002, 1]", "s");
  }
  if (!inRange(device_timeout_s, 0.002, 1.0)) {
    return rangeError("device_timeout", device_timeout_s, "[0.002, 1]", "s");
  }
  if (!inRange(heartbeat_period_s, 0.0, kMaxHeartbeatPeriodS, true)) {
    return rangeError("heartbeat_period", heartbeat_period_s, "(0, 0.010]", "s");
  }
  if (!inRange(ack_timeout_s, 0.005, 1.0)) {
    return rangeError("ack_timeout", ack_timeout_s, "[0.005, 1]", "s");
  }
  if (request_attempts < 1 || request_attempts > 100) {
    return rangeError("request_attempts", request_attempts, "[1, 100]", "");
  }
  if (!inRange(velocity_cutoff_hz, 0.0, 1e4, true)) {
    return rangeError("velocity_cutoff", velocity_cutoff_hz, "(0, 1e4]", "Hz");
  }
  return "";
}

DriverCore::DriverCore(const DriverConfig& config) : config_(config) {}

// ---------------------------------------------------------------- link

void DriverCore::onPortOpened(double now_s) {
  (void)now_s;
  port_open_ = true;
  device_alive_ = false;
  decoder_.reset();
  ++counters_.connections;
  send_delimiter_ = true;  // protocol.md 2.4: end whatever partial frame the device holds
  last_tx_s_ = -1e9;       // a heartbeat goes out at once
  auto_enable_done_ = false;
  want_enabled_ = false;
  have_last_cmd_seq_ = false;
  have_sample_ = false;
  device_status_ = 0;
  device_faults_ = 0;
  if (request_.active) {
    finishRequest(false, "the port was reopened");
  }
}

void DriverCore::onPortClosed(double now_s) {
  (void)now_s;
  loseDevice();
  port_open_ = false;
}

void DriverCore::loseDevice() {
  device_alive_ = false;
  want_enabled_ = false;
  output_nm_ = 0.0;
  sent_ma_ = 0;
  have_sample_ = false;
  if (request_.active) {
    finishRequest(false, "the device was lost");
  }
}

bool DriverCore::handleFrame(const Frame& frame, double now_s) {
  if (const auto* s = std::get_if<StateFrame>(&frame.payload)) {
    handleState(*s, frame.seq, now_s);
    return true;
  }
  if (const auto* a = std::get_if<Ack>(&frame.payload)) {
    handleAck(*a);
  }
  return false;
}

void DriverCore::handleState(const StateFrame& s, std::uint16_t seq, double now_s) {
  ++counters_.state_frames;
  if (device_alive_ && state_period_s_ > 0.0 &&
      now_s - last_state_s_ > kLateFrameFactor * state_period_s_) {
    ++counters_.late_state_frames;
  }

  // Interval since the previous sample on the device's clock, and the frames it spans.
  double dt_s = 0.0;
  if (have_sample_) {
    dt_s = static_cast<double>(s.device_time_us - last_device_time_us_) * 1e-6;
    const std::uint16_t spanned = static_cast<std::uint16_t>(seq - last_state_seq_);
    if (dt_s > 0.0 && dt_s < 0.1 && spanned >= 1 && spanned <= 100) {
      const double period = dt_s / spanned;
      state_period_s_ =
          state_period_s_ <= 0.0 ? period : state_period_s_ + 0.05 * (period - state_period_s_);
    }
  }
  last_state_seq_ = seq;

  if (!device_alive_) {
    auto_enable_done_ = false;  // a new episode of the device answering: auto_enable re-arms
  }
  device_alive_ = true;
  last_state_s_ = now_s;

  const bool had_fault = (device_faults_ != 0) || (device_status_ & status::kFault);
  const bool fault = (s.faults != 0) || (s.status & status::kFault);
  if (fault && !had_fault) {
    ++counters_.device_faults;
  }
  if ((fault || (s.status & status::kEstop)) && !request_.active) {
    want_enabled_ = false;  // a fault or the e-stop disabled the amplifier: it stays off
  }
  if (s.status & status::kEstop) {
    // The device's e-stop circuit is open: after its release torque comes back only by an
    // explicit enable, never by auto_enable (as after the host's e-stop).
    host_off_ = true;
  }
  // The amplifier went off by itself (its watchdog, a fault, the e-stop, a reboot): the host no
  // longer wants it on, and auto_enable may try again (autoEnableDue() refuses e-stops and
  // faults other than the watchdog's).
  const bool was_enabled = (device_status_ & status::kEnabled) != 0;
  if (was_enabled && !(s.status & status::kEnabled) && !host_off_) {
    want_enabled_ = false;
    auto_enable_done_ = false;
  }
  device_status_ = s.status;
  device_faults_ = s.faults;
  device_rx_errors_ = s.rx_error_count;
  applied_ma_ = s.applied_current_ma;
  measured_ma_ = s.motor_current_ma;

  // The state tells the outcome of a request whose Ack was lost.
  const bool device_enabled = (s.status & status::kEnabled) != 0;
  if (request_.active && request_.attempts > 0) {
    if (request_.type == FrameType::kEnable && device_enabled && !fault) {
      want_enabled_ = true;
      finishRequest(true, "enabled");
    } else if (request_.type == FrameType::kDisable && !device_enabled) {
      finishRequest(true, "disabled");
    }
  }
  // An amplifier enabled that the host does not want enabled (the driver restarted, or the device
  // was silent longer than the device timeout): disabled, or with auto_enable taken over by an
  // Enable (idempotent) when a controller is there.
  if (device_enabled && !want_enabled_ && !request_.active) {
    if (autoEnableDue(now_s)) {
      auto_enable_done_ = true;
      startRequest(FrameType::kEnable);
    } else {
      startRequest(FrameType::kDisable);
    }
  }

  // Round trip: the first State that shows a host frame's seq in last_command_seq.
  if (s.status & status::kCommandValid) {
    if (!have_last_cmd_seq_ || s.last_command_seq != last_seen_cmd_seq_) {
      const Sent& sent = sent_[s.last_command_seq & 0xFF];
      if (sent.time_s >= 0.0 && sent.seq == s.last_command_seq && s.last_command_age_us != 0xFFFF) {
        const double rtt = now_s - sent.time_s;
        if (rtt >= 0.0 && rtt < 1.0) {
          round_trip_.add(rtt);
          line_time_.add(std::max(0.0, rtt - s.last_command_age_us * 1e-6));
        }
      }
      last_seen_cmd_seq_ = s.last_command_seq;
      have_last_cmd_seq_ = true;
    }
  }

  // Joints.
  raw_counts_ = {{s.motor_counts, s.inner_knee_counts, s.outer_knee_counts}};
  const double tau = 1.0 / (2.0 * kPi * config_.velocity_cutoff_hz);
  const bool filter = have_sample_ && dt_s > 0.0 && dt_s <= 0.1;
  const double alpha = filter ? dt_s / (dt_s + tau) : 0.0;
  for (int j = 0; j < kJointCount; ++j) {
    const double q = jointAngle(j, raw_counts_[j]);
    if (filter) {
      const double raw_rate = (q - sample_.position_rad[j]) / dt_s;
      sample_.velocity_radps[j] += alpha * (raw_rate - sample_.velocity_radps[j]);
    } else {
      sample_.velocity_radps[j] = 0.0;
    }
    sample_.position_rad[j] = q;
  }
  sample_.host_time_s = now_s;
  sample_.device_time_us = s.device_time_us;
  sample_.hip_effort_nm = torqueForCurrent(s.motor_current_ma);
  sample_.applied_torque_nm = torqueForCurrent(s.applied_current_ma);
  last_device_time_us_ = s.device_time_us;
  have_sample_ = true;
}

void DriverCore::handleAck(const Ack& a) {
  ++counters_.acks;
  if (!request_.active || a.acked_type != static_cast<std::uint8_t>(request_.type)) {
    return;
  }
  const int sent = std::min<int>(request_.attempts, static_cast<int>(request_.seqs.size()));
  if (std::find(request_.seqs.begin(), request_.seqs.begin() + sent, a.acked_seq) ==
      request_.seqs.begin() + sent) {
    return;  // answers an earlier request
  }
  if (request_.type == FrameType::kDisable) {
    finishRequest(true, "disabled");
    return;
  }
  if (a.result == static_cast<std::uint8_t>(AckResult::kAccepted)) {
    want_enabled_ = true;
    finishRequest(true, "enabled");
    return;
  }
  ++counters_.enables_rejected;
  want_enabled_ = false;
  finishRequest(false, a.result == static_cast<std::uint8_t>(AckResult::kRejectedEstop)
                           ? "the device refused Enable: its e-stop circuit is open"
                           : "the device refused Enable: a fault's cause is still present");
}

// ---------------------------------------------------------------- commands

void DriverCore::onCommand(double torque_nm, double now_s) {
  ++counters_.commands;
  double value = torque_nm;
  safety_zero_ = false;
  if (!std::isfinite(value)) {
    ++counters_.commands_nan;
    value = 0.0;
    safety_zero_ = true;
  } else if (std::fabs(value) > config_.reject_torque_nm) {
    ++counters_.commands_out_of_range;
    value = 0.0;
    safety_zero_ = true;
  } else if (std::fabs(value) > config_.max_torque_nm) {
    ++counters_.commands_clamped;
  }
  command_nm_ = value;
  command_time_s_ = now_s;
  have_command_ = true;
  command_dirty_ = true;
  command_expired_ = false;
}

void DriverCore::onCommandStampRejected() {
  ++counters_.commands;
  ++counters_.commands_bad_stamp;
}

bool DriverCore::autoEnableDue(double now_s) const {
  if (!config_.auto_enable || auto_enable_done_ || host_estop_ || host_off_ || !device_alive_ ||
      !commandFresh(now_s) || (device_status_ & status::kEstop)) {
    return false;
  }
  // Disabled, or latched by nothing but the watchdog (a link hiccup, its cause gone).
  return device_faults_ == 0 || device_faults_ == protocol::fault::kCommandTimeout;
}

bool DriverCore::commandFresh(double now_s) const {
  return have_command_ && now_s - command_time_s_ < config_.command_timeout_s - kCommandLinkMarginS;
}

double DriverCore::targetTorque(double now_s) const {
  if (!commandFresh(now_s)) {
    return 0.0;
  }
  return std::clamp(command_nm_, -config_.max_torque_nm, config_.max_torque_nm);
}

void DriverCore::updateTimeouts(double now_s) {
  if (port_open_ && device_alive_ && now_s - last_state_s_ > config_.device_timeout_s) {
    ++counters_.device_timeouts;
    loseDevice();
  }
  if (have_command_ && !command_expired_ && !commandFresh(now_s)) {
    command_expired_ = true;
    if (state() == DriverState::kEnabled) {
      ++counters_.command_timeouts;
    }
  }
}

// ---------------------------------------------------------------- output

std::size_t DriverCore::send(const protocol::Payload& payload, double now_s, std::uint8_t* out,
                             std::size_t capacity) {
  const std::uint16_t seq = encoder_.nextSequence();
  const std::size_t n = encoder_.encode(payload, out, capacity);
  if (n == 0) {
    return 0;
  }
  sent_[seq & 0xFF] = Sent{seq, now_s};
  last_tx_s_ = now_s;
  counters_.bytes_sent += n;
  return n;
}

std::size_t DriverCore::poll(double now_s, std::uint8_t* out, std::size_t capacity) {
  updateTimeouts(now_s);
  if (!port_open_) {
    return 0;
  }
  std::size_t n = 0;
  if (send_delimiter_ && capacity > 0) {
    out[n++] = protocol::kDelimiter;
    ++counters_.bytes_sent;
    send_delimiter_ = false;
  }

  if (autoEnableDue(now_s) && !request_.active) {
    auto_enable_done_ = true;
    startRequest(FrameType::kEnable);
  }

  // Enable / Disable, re-sent without an Ack.
  if (request_.active &&
      (request_.attempts == 0 || now_s - request_.sent_s >= config_.ack_timeout_s)) {
    if (request_.attempts >= config_.request_attempts) {
      if (request_.type == FrameType::kEnable) {
        ++counters_.enables_rejected;
      }
      std::ostringstream why;
      why << "no Ack from the device after " << request_.attempts << " "
          << protocol::typeName(request_.type) << " frames";
      finishRequest(false, why.str());
    } else {
      const bool enable = request_.type == FrameType::kEnable;
      const std::uint16_t seq = encoder_.nextSequence();
      const std::size_t k = enable ? send(Enable{}, now_s, out + n, capacity - n)
                                   : send(Disable{}, now_s, out + n, capacity - n);
      if (k > 0) {
        n += k;
        request_.seqs[static_cast<std::size_t>(request_.attempts) % request_.seqs.size()] = seq;
        ++request_.attempts;
        request_.sent_s = now_s;
        ++(enable ? counters_.enable_attempts : counters_.disable_attempts);
      }
    }
  }

  const bool due = now_s - last_tx_s_ >= config_.heartbeat_period_s;
  if (state() == DriverState::kEnabled) {
    const double target = targetTorque(now_s);
    double torque = target;
    bool limited = false;
    if (commandFresh(now_s) && !safety_zero_) {
      const double dt = std::clamp(now_s - output_time_s_, 0.0, kRateLimitMaxIntervalS);
      const double step = config_.max_torque_rate_nm_per_s * dt;
      if (std::fabs(target - output_nm_) > step) {
        torque = output_nm_ + std::copysign(step, target - output_nm_);
        limited = true;
      }
    }
    // else: timeout, NaN, out of range: zero at once, not ramped.
    output_nm_ = torque;
    output_time_s_ = now_s;
    const std::int16_t ma = currentForTorque(torque);
    if (command_dirty_ || ma != sent_ma_ || due) {
      const std::size_t k = send(TorqueCommand{ma}, now_s, out + n, capacity - n);
      if (k > 0) {
        n += k;
        sent_ma_ = ma;
        command_dirty_ = false;
        ++counters_.torque_frames_sent;
        if (limited) {
          ++counters_.commands_rate_limited;
        }
      }
    }
  } else {
    output_nm_ = 0.0;
    output_time_s_ = now_s;
    command_dirty_ = false;
    const bool device_enabled = device_alive_ && (device_status_ & status::kEnabled);
    if ((device_enabled && sent_ma_ != 0) || due) {
      std::size_t k = 0;
      if (device_enabled) {  // never a heartbeat that would keep an old torque alive
        k = send(TorqueCommand{0}, now_s, out + n, capacity - n);
        if (k > 0) {
          ++counters_.torque_frames_sent;
        }
      } else {
        k = send(Heartbeat{}, now_s, out + n, capacity - n);
        if (k > 0) {
          ++counters_.heartbeats_sent;
        }
      }
      if (k > 0) {
        n += k;
        sent_ma_ = 0;
      }
    }
  }
  return n;
}

double DriverCore::nextWakeup(double now_s) const {
  if (!port_open_) {
    return now_s + 1.0;
  }
  double t = last_tx_s_ + config_.heartbeat_period_s;
  if (device_alive_) {
    t = std::min(t, last_state_s_ + config_.device_timeout_s + 1e-6);
  }
  if (request_.active) {
    t = std::min(t, request_.attempts == 0 ? now_s : request_.sent_s + config_.ack_timeout_s);
  }
  if (autoEnableDue(now_s)) {
    t = now_s;
  }
  if (commandFresh(now_s)) {
    t = std::min(t, command_time_s_ + config_.command_timeout_s - kCommandLinkMarginS);
    if (state() == DriverState::kEnabled && std::fabs(targetTorque(now_s) - output_nm_) > 1e-12) {
      t = std::min(t, now_s + kRateLimitMaxIntervalS);
    }
  }
  return std::max(t, now_s);
}

// ---------------------------------------------------------------- requests

std::uint32_t DriverCore::startRequest(FrameType type) {
  if (request_.active) {
    finishRequest(false, "superseded by a newer request");
  }
  request_ = Request{};
  request_.active = true;
  request_.id = ++next_request_id_;
  request_.type = type;
  history_[request_.id % history_.size()] = {request_.id, {RequestOutcome::kPending, ""}};
  return request_.id;
}

void DriverCore::finishRequest(bool success, const std::string& message) {
  if (!request_.active) {
    return;
  }
  request_.active = false;
  history_[request_.id % history_.size()] = {
      request_.id, {success ? RequestOutcome::kSucceeded : RequestOutcome::kFailed, message}};
}

RequestStatus DriverCore::requestStatus(std::uint32_t id) const {
  const auto& entry = history_[id % history_.size()];
  if (id == 0 || entry.first != id) {
    return {RequestOutcome::kNone, "unknown request"};
  }
  return entry.second;
}

std::uint32_t DriverCore::requestEnable(double now_s, std::string* why) {
  (void)now_s;
  if (host_estop_) {
    *why = "the host e-stop is latched: call reset_estop first";
    return 0;
  }
  if (!port_open_ || !device_alive_) {
    *why = "the device is not connected (no State frames)";
    return 0;
  }
  if (device_status_ & status::kEstop) {
    *why = "the device's e-stop circuit is open";
    return 0;
  }
  host_off_ = false;
  return startRequest(FrameType::kEnable);
}

std::uint32_t DriverCore::requestDisable(double now_s) {
  (void)now_s;
  host_off_ = true;  // auto_enable leaves it off until the operator's enable
  want_enabled_ = false;
  output_nm_ = 0.0;
  const std::uint32_t id = startRequest(FrameType::kDisable);
  if (!port_open_) {
    finishRequest(true, "not connected: torque is zero");
  }
  return id;
}

void DriverCore::estop(double now_s) {
  host_estop_ = true;
  requestDisable(now_s);
}

bool DriverCore::resetEstop(std::string* why) {
  if (!host_estop_) {
    *why = "no host e-stop was latched";
    return true;
  }
  host_estop_ = false;
  *why = "host e-stop reset; call enable to enable";
  return true;
}

bool DriverCore::calibrate(std::string* why) {
  if (!have_sample_ || !device_alive_) {
    *why = "no State frame from the device yet";
    return false;
  }
  if (want_enabled_ || state() == DriverState::kEnabled) {
    *why = "disable first: the zero must not move under a running controller";
    return false;
  }
  config_.calibration.counts_at_pose = raw_counts_;
  for (int j = 0; j < kJointCount; ++j) {
    sample_.position_rad[j] = jointAngle(j, raw_counts_[j]);
    sample_.velocity_radps[j] = 0.0;
  }
  std::ostringstream s;
  s << "calibrated: counts at the pose hip " << raw_counts_[kHip] << ", inner_knee "
    << raw_counts_[kInnerKnee] << ", outer_knee " << raw_counts_[kOuterKnee];
  *why = s.str();
  return true;
}

// ---------------------------------------------------------------- queries

DriverState DriverCore::state() const {
  if (!port_open_ || !device_alive_) {
    return DriverState::kDisconnected;
  }
  if (host_estop_ || (device_status_ & status::kEstop)) {
    return DriverState::kEstop;
  }
  if (device_faults_ != 0 || (device_status_ & status::kFault)) {
    return DriverState::kFault;
  }
  if ((device_status_ & status::kEnabled) && want_enabled_) {
    return DriverState::kEnabled;
  }
  return DriverState::kConnectedDisabled;
}

DriverSnapshot DriverCore::snapshot(double now_s) const {
  DriverSnapshot s;
  s.state = state();
  s.port_open = port_open_;
  s.device_alive = device_alive_;
  s.want_enabled = want_enabled_;
  s.host_estop = host_estop_;
  s.enable_required = host_off_;
  s.have_command = have_command_;
  s.command_fresh = commandFresh(now_s);
  s.request_pending = request_.active;
  s.device_status = device_status_;
  s.device_faults = device_faults_;
  s.device_rx_errors = device_rx_errors_;
  s.applied_current_ma = applied_ma_;
  s.measured_current_ma = measured_ma_;
  s.sent_current_ma = sent_ma_;
  s.output_torque_nm = torqueForCurrent(sent_ma_);
  s.state_period_s = state_period_s_;
  s.last_state_host_s = last_state_s_;
  s.link = decoder_.stats();
  s.counters = counters_;
  s.calibration = config_.calibration;
  return s;
}

double DriverCore::jointAngle(int joint, std::int32_t counts) const {
  const std::int32_t d = countDifference(counts, config_.calibration.counts_at_pose[joint]);
  const double rad = joint == kHip ? config_.units.hipRad(d) : config_.units.kneeRad(d);
  return config_.signs[joint] * rad + config_.calibration.pose_rad[joint];
}

std::int16_t DriverCore::currentForTorque(double torque_nm) const {
  return config_.units.currentMaForHipTorque(config_.current_sign * torque_nm);
}

double DriverCore::torqueForCurrent(std::int32_t current_ma) const {
  return config_.current_sign * config_.units.hipTorqueNm(current_ma);
}

}  // namespace walker_driver
