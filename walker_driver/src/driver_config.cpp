// DriverConfig's validation and the joints' names.
#include <cmath>
#include <sstream>

#include "walker_control/joint_names.h"
#include "walker_driver/driver_core.h"

namespace walker_driver {

namespace {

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

}  // namespace

std::string describeReading(const ReadingFinding& f) {
  std::ostringstream s;
  switch (f.kind) {
    case ReadingFault::kNone:
      return "";
    case ReadingFault::kCountJump:
      s << jointName(f.joint.joint) << " encoder jumped " << f.count_change
        << " counts: " << walker_control::describe(f.joint);
      break;
    case ReadingFault::kAngle:
    case ReadingFault::kRate:
      s << walker_control::describe(f.joint);
      break;
    case ReadingFault::kCurrent:
      s << "motor current " << f.current_ma << " mA (" << f.current_name << ") is beyond +-"
        << f.max_current_ma << " mA (max_motor_current)";
      break;
  }
  return s.str();
}

const char* jointName(int joint) {
  static_assert(
      kHip == 0 && kInnerKnee == 1 && kOuterKnee == 2 &&
          static_cast<std::size_t>(kJointCount) == walker_control::kWalkerJointNames.size(),
      "the driver's joint order is the suite's");
  return joint >= 0 && joint < kJointCount ? walker_control::kWalkerJointNames[joint] : "?";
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
  const std::string margins = plausibility.margins().validate();
  if (!margins.empty()) {
    return "joint plausibility: " + margins;
  }
  if (max_motor_current_ma < 1 || max_motor_current_ma > 32767) {
    return rangeError("max_motor_current", max_motor_current_ma, "[1, 32767]", "mA");
  }
  // The driver must not fault on its own saturated command.
  const double max_command_ma =
      max_torque_nm / (units.torque_constant_nm_per_a * units.gear_ratio) * 1e3;
  if (max_command_ma > max_motor_current_ma) {
    std::ostringstream s;
    s << "max_torque = " << max_torque_nm << " N m needs " << max_command_ma
      << " mA, more than max_motor_current = " << max_motor_current_ma
      << " mA (a current beyond it is a fault): lower max_torque or raise max_motor_current";
    return s.str();
  }
  return "";
}

}  // namespace walker_driver
