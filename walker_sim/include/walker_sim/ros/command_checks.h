// What the simulation node does with a received HipTorque, without node handles (unit-tested
// and fuzzed): a command is obeyed only when its torque is finite and within the reject limit,
// its stamp is usable (walker_ros_utils/stamp_checks.h; real time only: in lockstep the stamp
// is matched to the awaited state, never computed with) and it comes from the command source.
#pragma once

#include <ros/time.h>
#include <walker_msgs/HipTorque.h>
#include <walker_ros_utils/command_source.h>
#include <walker_ros_utils/stamp_checks.h>

#include <cstdint>
#include <string>

namespace walker_sim {
enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kNonFinite,        // torque_nm NaN or infinite
  kOutOfRange,       // |torque_nm| above the reject limit
  kStampOutOfRange,  // real time: the stamp is malformed or outside the window
  kForeignSource,    // not from the command source
};
const char* commandVerdictName(CommandVerdict verdict);

struct CommandChecks {
  double reject_above_nm = 50.0;
  bool check_stamp = true;  // real time
  walker_ros_utils::StampWindow stamp_window;
};

// Judges msg (from caller_id, received at now). The gate counts the foreign ones.
CommandVerdict checkCommand(const walker_msgs::HipTorque& msg, const std::string& caller_id,
                            const ros::Time& now, const CommandChecks& checks,
                            walker_ros_utils::CommandSourceGate* gate);

}  // namespace walker_sim
