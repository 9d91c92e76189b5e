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

using protocol::kPi;

namespace {

std::int32_t countDifference(std::int32_t a, std::int32_t b) {
  // Two's complement wrap (protocol.md 8): differences are taken modulo 2^32.
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}

}  // namespace

DriverCore::DriverCore(const DriverConfig& config) : config_(config) {}

// ---------------------------------------------------------------- link

void DriverCore::onPortOpened(double now_s) {
  (void)now_s;
  apply(SafetyEvent::kPortOpened);
  decoder_.reset();
  ++counters_.connections;
  send_delimiter_ = true;  // protocol.md 2.4: end whatever partial frame the device holds
  last_tx_s_ = -1e9;       // a heartbeat goes out at once
  auto_enable_done_ = false;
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
  loseDevice(SafetyEvent::kPortClosed);
}

void DriverCore::loseDevice(SafetyEvent event) {
  apply(event);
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

bool DriverCore::apply(SafetyEvent event) {
  const SafetyTransition t = transition(safety_, event);
  if (t.accepted && t.next != safety_) {
    safety_ = t.next;
    safety_reason_ = t.reason;
  }
  return t.accepted;
}

void DriverCore::handleState(const StateFrame& s, std::uint16_t seq, double now_s) {
  ++counters_.state_frames;
  if (answering() && state_period_s_ > 0.0 &&
      now_s - last_state_s_ > kLateFrameFactor * state_period_s_) {
    ++counters_.late_state_frames;
  }
  const double dt_s = trackStatePeriod(s, seq, now_s);
  applyDeviceReport(s, now_s);
  measureRoundTrip(s, now_s);
  const bool had_sample = have_sample_;
  const std::array<std::int32_t, kJointCount> previous_counts = raw_counts_;
  updateJoints(s, dt_s, now_s);
  // Before the torque path: poll() after this frame sends zero when it latched the fault.
  onReadings(judgeReadings(had_sample, previous_counts, dt_s));
}

ReadingFinding DriverCore::judgeReadings(bool with_previous,
                                         const std::array<std::int32_t, kJointCount>& previous,
                                         double dt_s) const {
  const walker_control::JointPlausibility& check = config_.plausibility;
  ReadingFinding r;
  // The velocity filter's interval: a longer gap (or a device clock that did not advance)
  // bounds no change.
  if (with_previous && dt_s > 0.0 && dt_s <= 0.1) {
    for (int j = 0; j < kJointCount; ++j) {
      const std::int32_t d = countDifference(raw_counts_[j], previous[j]);
      const double rad = j == kHip ? config_.units.hipRad(d) : config_.units.kneeRad(d);
      r.joint = check.step(j, rad, dt_s);
      if (r.joint.found()) {
        r.kind = ReadingFault::kCountJump;
        r.count_change = d;
        return r;
      }
    }
  }
  r.joint = check.check(sample_.position_rad, &sample_.velocity_radps);
  if (r.joint.found()) {
    r.kind = r.joint.kind == walker_control::Implausibility::kAngle ? ReadingFault::kAngle
                                                                    : ReadingFault::kRate;
    return r;
  }
  r.joint = {};
  const std::int32_t limit = config_.max_motor_current_ma;
  const std::pair<const char*, std::int32_t> currents[] = {{"measured", measured_ma_},
                                                           {"applied", applied_ma_}};
  for (const auto& c : currents) {
    if (c.second > limit || c.second < -limit) {
      r.kind = ReadingFault::kCurrent;
      r.current_name = c.first;
      r.current_ma = c.second;
      r.max_current_ma = limit;
      return r;
    }
  }
  return r;
}

void DriverCore::onReadings(const ReadingFinding& finding) {
  readings_plausible_ = !finding.found();
  if (readings_plausible_) {
    return;
  }
  last_implausible_ = finding;
  switch (finding.kind) {
    case ReadingFault::kCountJump:
      ++counters_.implausible_count_jumps;
      break;
    case ReadingFault::kAngle:
      ++counters_.implausible_angles;
      break;
    case ReadingFault::kRate:
      ++counters_.implausible_rates;
      break;
    default:
      ++counters_.implausible_currents;
      break;
  }
  const bool latched = safety_.arming == Arming::kFaultLatched;
  apply(SafetyEvent::kImplausibleReading);
  if (latched || safety_.arming != Arming::kFaultLatched) {
    return;  // latched before, or the host e-stop stays
  }
  ++counters_.reading_faults;
  latched_reading_ = finding;
  output_nm_ = 0.0;  // the zero is not ramped
  if (request_.active && request_.type == FrameType::kEnable) {
    finishRequest(false, "a reading is implausible: torque stays zero");
  }
  if ((device_status_ & status::kEnabled) &&
      !(request_.active && request_.type == FrameType::kDisable)) {
    startRequest(FrameType::kDisable);  // goes out with the zero in the next poll()
  }
}

double DriverCore::trackStatePeriod(const StateFrame& s, std::uint16_t seq, double now_s) {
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
  if (!answering()) {
    auto_enable_done_ = false;  // a new episode of the device answering: auto_enable re-arms
    apply(SafetyEvent::kStateFrame);
  }
  last_state_s_ = now_s;
  return dt_s;
}

void DriverCore::applyDeviceReport(const StateFrame& s, double now_s) {
  const bool had_fault = (device_faults_ != 0) || (device_status_ & status::kFault);
  const bool fault = (s.faults != 0) || (s.status & status::kFault);
  const bool device_estop = (s.status & status::kEstop) != 0;
  if (fault && !had_fault) {
    ++counters_.device_faults;
  }
  if ((fault || device_estop) && !request_.active) {
    apply(SafetyEvent::kDeviceFault);  // a fault or the e-stop disabled the amplifier: it stays off
  }
  if (device_estop) {
    // After its release torque comes back only by an explicit enable, never by auto_enable, nor
    // by an Enable sent before it opened (re-sent until its Ack, the device would accept it).
    apply(SafetyEvent::kDeviceEstop);
    if (request_.active && request_.type == FrameType::kEnable) {
      finishRequest(false, "the device's e-stop circuit opened: call enable after its release");
    }
  }
  // The amplifier went off by itself (its watchdog, a fault, a reboot): auto_enable may try
  // again (autoEnableDue() refuses e-stops and faults other than the watchdog's).
  const bool was_enabled = (device_status_ & status::kEnabled) != 0;
  const bool device_enabled = (s.status & status::kEnabled) != 0;
  if (was_enabled && !device_enabled && apply(SafetyEvent::kAmplifierOff)) {
    auto_enable_done_ = false;
  }
  device_status_ = s.status;
  device_faults_ = s.faults;
  device_rx_errors_ = s.rx_error_count;
  applied_ma_ = s.applied_current_ma;
  measured_ma_ = s.motor_current_ma;

  // The state tells the outcome of a request whose Ack was lost.
  if (request_.active && request_.attempts > 0) {
    if (request_.type == FrameType::kEnable && device_enabled && !fault) {
      apply(SafetyEvent::kEnableAccepted);
      finishRequest(true, "enabled");
    } else if (request_.type == FrameType::kDisable && !device_enabled) {
      finishRequest(true, "disabled");
    }
  }
  // An amplifier enabled that the host does not want enabled (the driver restarted, or the device
  // was silent longer than the device timeout): disabled, or with auto_enable taken over by an
  // Enable (idempotent) when a controller is there.
  if (device_enabled && !torqueWanted(safety_.arming) && !request_.active) {
    if (autoEnableDue(now_s)) {
      auto_enable_done_ = true;
      startRequest(FrameType::kEnable);
    } else {
      startRequest(FrameType::kDisable);
    }
  }
}

void DriverCore::measureRoundTrip(const StateFrame& s, double now_s) {
  // The first State that shows a host frame's seq in last_command_seq.
  if (!(s.status & status::kCommandValid) ||
      (have_last_cmd_seq_ && s.last_command_seq == last_seen_cmd_seq_)) {
    return;
  }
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

void DriverCore::updateJoints(const StateFrame& s, double dt_s, double now_s) {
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
    apply(SafetyEvent::kEnableAccepted);
    finishRequest(true, "enabled");
    return;
  }
  ++counters_.enables_rejected;
  apply(SafetyEvent::kEnableRefused);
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
  if (!config_.auto_enable || auto_enable_done_ || enableRequired(safety_.arming) || !answering() ||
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
  if (answering() && now_s - last_state_s_ > config_.device_timeout_s) {
    ++counters_.device_timeouts;
    loseDevice(SafetyEvent::kDeviceTimeout);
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
  if (safety_.link == Link::kPortClosed) {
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
  n += sendRequestFrame(now_s, out + n, capacity - n);
  if (state() == DriverState::kEnabled) {
    n += sendTorque(now_s, out + n, capacity - n);
  } else {
    n += sendZeroOrHeartbeat(now_s, out + n, capacity - n);
  }
  return n;
}

// Enable / Disable, re-sent without an Ack.
std::size_t DriverCore::sendRequestFrame(double now_s, std::uint8_t* out, std::size_t capacity) {
  if (!request_.active ||
      (request_.attempts != 0 && now_s - request_.sent_s < config_.ack_timeout_s)) {
    return 0;
  }
  if (request_.attempts >= config_.request_attempts) {
    if (request_.type == FrameType::kEnable) {
      ++counters_.enables_rejected;
    }
    std::ostringstream why;
    why << "no Ack from the device after " << request_.attempts << " "
        << protocol::typeName(request_.type) << " frames";
    finishRequest(false, why.str());
    return 0;
  }
  const bool enable = request_.type == FrameType::kEnable;
  const std::uint16_t seq = encoder_.nextSequence();
  const std::size_t k =
      enable ? send(Enable{}, now_s, out, capacity) : send(Disable{}, now_s, out, capacity);
  if (k > 0) {
    request_.seqs[static_cast<std::size_t>(request_.attempts) % request_.seqs.size()] = seq;
    ++request_.attempts;
    request_.sent_s = now_s;
    ++(enable ? counters_.enable_attempts : counters_.disable_attempts);
  }
  return k;
}

// Enabled: the command, saturated and rate-limited; a safety zero (timeout, NaN, out of range)
// at once, not ramped.
std::size_t DriverCore::sendTorque(double now_s, std::uint8_t* out, std::size_t capacity) {
  const bool due = now_s - last_tx_s_ >= config_.heartbeat_period_s;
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
  output_nm_ = torque;
  output_time_s_ = now_s;
  const std::int16_t ma = currentForTorque(torque);
  if (!command_dirty_ && ma == sent_ma_ && !due) {
    return 0;
  }
  const std::size_t k = send(TorqueCommand{ma}, now_s, out, capacity);
  if (k > 0) {
    sent_ma_ = ma;
    command_dirty_ = false;
    ++counters_.torque_frames_sent;
    if (limited) {
      ++counters_.commands_rate_limited;
    }
  }
  return k;
}

// Not enabled: zero. An amplifier that is on gets TorqueCommand 0, never a heartbeat that
// would keep an old torque alive; otherwise heartbeats keep the link up.
std::size_t DriverCore::sendZeroOrHeartbeat(double now_s, std::uint8_t* out, std::size_t capacity) {
  const bool due = now_s - last_tx_s_ >= config_.heartbeat_period_s;
  output_nm_ = 0.0;
  output_time_s_ = now_s;
  command_dirty_ = false;
  const bool device_enabled = answering() && (device_status_ & status::kEnabled);
  if (!(device_enabled && sent_ma_ != 0) && !due) {
    return 0;
  }
  std::size_t k = 0;
  if (device_enabled) {
    k = send(TorqueCommand{0}, now_s, out, capacity);
    if (k > 0) {
      ++counters_.torque_frames_sent;
    }
  } else {
    k = send(Heartbeat{}, now_s, out, capacity);
    if (k > 0) {
      ++counters_.heartbeats_sent;
    }
  }
  if (k > 0) {
    sent_ma_ = 0;
  }
  return k;
}

double DriverCore::nextWakeup(double now_s) const {
  if (safety_.link == Link::kPortClosed) {
    return now_s + 1.0;
  }
  double t = last_tx_s_ + config_.heartbeat_period_s;
  if (answering()) {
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

// ---------------------------------------------------------------- conversions and state

DriverState DriverCore::state() const {
  return driverStateOf(safety_, device_status_, device_faults_);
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
