// DriverCore's operator side: the Enable/Disable requests and their outcomes, the host e-stop,
// the calibration, and the queries (the state, the snapshot). The safety state changes only
// through DriverCore::apply() (driver_state.h's transition()).
#include <sstream>

#include "walker_driver/driver_core.h"

namespace walker_driver {

using protocol::FrameType;
namespace status = protocol::status;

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
  const SafetyTransition t = transition(safety_, SafetyEvent::kEnableRequested);
  if (!t.accepted) {
    *why = t.reason;
    return 0;
  }
  if (device_status_ & status::kEstop) {
    *why = "the device's e-stop circuit is open";
    return 0;
  }
  if (!readings_plausible_) {
    *why = "the readings are still implausible (" + describeReading(last_implausible_) +
           "): the fault clears by an enable once they are plausible";
    return 0;
  }
  apply(SafetyEvent::kEnableRequested);
  return startRequest(FrameType::kEnable);
}

std::uint32_t DriverCore::requestDisable(double now_s) {
  (void)now_s;
  apply(SafetyEvent::kDisableRequested);  // auto_enable leaves it off until the operator's enable
  output_nm_ = 0.0;
  const std::uint32_t id = startRequest(FrameType::kDisable);
  if (safety_.link == Link::kPortClosed) {
    finishRequest(true, "not connected: torque is zero");
  }
  return id;
}

void DriverCore::estop(double now_s) {
  apply(SafetyEvent::kEstop);
  requestDisable(now_s);
}

bool DriverCore::resetEstop(std::string* why) {
  const SafetyTransition t = transition(safety_, SafetyEvent::kEstopReset);
  apply(SafetyEvent::kEstopReset);
  *why = t.reason;  // "no host e-stop was latched" is no failure either
  return true;
}

bool DriverCore::calibrate(std::string* why) {
  if (!have_sample_ || !answering()) {
    *why = "no State frame from the device yet";
    return false;
  }
  if (torqueWanted(safety_.arming) || state() == DriverState::kEnabled) {
    *why = "disable first: the zero must not move under a running controller";
    return false;
  }
  config_.calibration.counts_at_pose = raw_counts_;
  for (int j = 0; j < kJointCount; ++j) {
    sample_.position_rad[j] = jointAngle(j, raw_counts_[j]);
    sample_.velocity_radps[j] = 0.0;
  }
  // The angles are new: a fault's cause may be gone (or appear). The counts did not change.
  const ReadingFinding finding = judgeReadings(false, raw_counts_, 0.0);
  readings_plausible_ = !finding.found();
  if (!readings_plausible_) {
    last_implausible_ = finding;
  }
  std::ostringstream s;
  s << "calibrated: counts at the pose hip " << raw_counts_[kHip] << ", inner_knee "
    << raw_counts_[kInnerKnee] << ", outer_knee " << raw_counts_[kOuterKnee];
  *why = s.str();
  return true;
}

// ---------------------------------------------------------------- queries

DriverSnapshot DriverCore::snapshot(double now_s) const {
  DriverSnapshot s;
  s.state = state();
  s.safety = safety_;
  s.safety_reason = safety_reason_;
  s.port_open = safety_.link != Link::kPortClosed;
  s.device_alive = answering();
  s.want_enabled = torqueWanted(safety_.arming);
  s.host_estop = safety_.arming == Arming::kEstopLatched;
  s.enable_required = enableRequired(safety_.arming);
  s.reading_fault = safety_.arming == Arming::kFaultLatched;
  s.readings_plausible = readings_plausible_;
  s.latched_reading = latched_reading_;
  s.last_implausible = last_implausible_;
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

}  // namespace walker_driver
