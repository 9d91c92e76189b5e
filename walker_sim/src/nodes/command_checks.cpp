#include "walker_sim/ros/command_checks.h"

#include <cmath>

namespace walker_sim {
const char* commandVerdictName(CommandVerdict verdict) {
  switch (verdict) {
    case CommandVerdict::kAccepted:
      return "accepted";
    case CommandVerdict::kNonFinite:
      return "non-finite";
    case CommandVerdict::kOutOfRange:
      return "out of range";
    case CommandVerdict::kStampOutOfRange:
      return "stamp out of range";
    case CommandVerdict::kForeignSource:
      return "not from the command source";
  }
  return "unknown";
}

CommandVerdict checkCommand(const walker_msgs::HipTorque& msg, const std::string& caller_id,
                            const ros::Time& now, const CommandChecks& checks,
                            walker_ros_utils::CommandSourceGate* gate) {
  if (!std::isfinite(msg.torque_nm)) return CommandVerdict::kNonFinite;
  if (std::abs(msg.torque_nm) > checks.reject_above_nm) return CommandVerdict::kOutOfRange;
  if (checks.check_stamp && !walker_ros_utils::stampAccepted(walker_ros_utils::checkStamp(
                                msg.header.stamp, now, checks.stamp_window)))
    return CommandVerdict::kStampOutOfRange;
  if (msg.header.stamp.nsec >= 1000000000U) return CommandVerdict::kStampOutOfRange;
  if (gate && !gate->accept(caller_id)) return CommandVerdict::kForeignSource;
  return CommandVerdict::kAccepted;
}

}  // namespace walker_sim
