// walker_driver_node's parameters (private namespace): the one table the node reads and checks
// them from (walker_ros_utils::ParamChecker, walker_ros_utils::readTable: each row into its field
// of NodeOptions), its README's table (walker_ros_utils::markdownTable) and what
// test_param_tables checks config/driver.yaml against. The defaults are DriverCore's named
// constants (driver_core.h) and the protocol's units (units.h, protocol.h). command_source (a name
// or a list) is read by loadCommandSources and stands here as text.
#pragma once

#include <walker_control/joint_plausibility.h>
#include <walker_ros_utils/param_table.h>
#include <walker_ros_utils/stamp_checks.h>

#include <limits>
#include <set>
#include <string>
#include <vector>

#include "walker_driver/driver_core.h"
#include "walker_driver/protocol.h"
#include "walker_driver/units.h"

namespace walker_driver {
// A command's stamp (the JointState stamp the controller answers: this driver's own clock) may
// lie at most this far before / after the driver's clock when the command arrives.
constexpr double kDefaultMaxCommandStampAgeS = 1.0;
constexpr double kDefaultMaxCommandStampAheadS = 0.1;

// What the node's parameters are read into (each row of driverParams() bound to its field).
struct NodeOptions {
  std::string port;
  int baud = protocol::kDefaultBaudRate;
  double reconnect_period_s = 0.5;
  // The caller ids obeyed on walker/hip_torque; empty: every publisher (unsafe).
  std::vector<std::string> command_sources;
  walker_ros_utils::StampWindow command_stamp_window;
  // joint_angle_margin, joint_velocity_factor: with the URDF's limits, core.plausibility.
  walker_control::PlausibilityMargins joint_margins;
  std::string robot_description_param;
  DriverConfig core;
};

inline const walker_ros_utils::ParamTable& driverParams() {
  using namespace walker_ros_utils;  // NOLINT: the table's helpers
  using O = NodeOptions;             // each row's field
  constexpr ParamBound kOpen = ParamBound::kOpen;
  constexpr int kIntMin = std::numeric_limits<int>::min();
  constexpr int kIntMax = std::numeric_limits<int>::max();
  static const ParamTable table = {
      textParam("port", "/dev/ttyUSB0",
                "the serial device (or a symlink to it, e.g. the emulator's ~link)")
          .to(&O::port),
      integerParam("baud", static_cast<int>(protocol::kDefaultBaudRate), 9600, 4000000,
                   "8N1; one of the termios rates (protocol.md 1)")
          .to(&O::baud),
      numberParam("reconnect_period", 0.5, 0.01, 60.0, "s",
                  "how often a closed or lost port is tried again")
          .to(&O::reconnect_period_s),
      textParam("command_source", "walker_control",
                "the only publisher obeyed (a node name resolved in the driver's namespace, or a "
                "list of them); '' obeys every publisher: unsafe"),
      numberParam("max_command_stamp_age", kDefaultMaxCommandStampAgeS, 0.0, 3600.0, "s",
                  "a command stamped longer ago is rejected (counted, not applied)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.command_stamp_window.max_age_s; }),
      numberParam("max_command_stamp_ahead", kDefaultMaxCommandStampAheadS, 0.0, 3600.0, "s",
                  "a command stamped further ahead is rejected (counted, not applied)")
          .to<O>([](auto& o) -> auto& { return o.command_stamp_window.max_ahead_s; }),
      numberParam("command_timeout", kDefaultCommandTimeoutS, kCommandLinkMarginS, 1.0, "s",
                  "a command is applied at most this long; then zero torque", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.command_timeout_s; }),
      numberParam("device_timeout", kDefaultDeviceTimeoutS, 0.002, 1.0, "s",
                  "no State frame for this long -> disconnected, zero torque")
          .to<O>([](auto& o) -> auto& { return o.core.device_timeout_s; }),
      numberParam("heartbeat_period", kDefaultHeartbeatPeriodS, 0.0, kMaxHeartbeatPeriodS, "s",
                  "the longest the driver stays silent (the device's watchdog: 20 ms)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.heartbeat_period_s; }),
      numberParam("ack_timeout", kDefaultAckTimeoutS, 0.005, 1.0, "s",
                  "Enable/Disable re-sent without an Ack (protocol.md 7)")
          .to<O>([](auto& o) -> auto& { return o.core.ack_timeout_s; }),
      integerParam("request_attempts", kDefaultRequestAttempts, 1, 100,
                   "Enable frames before the enable service gives up")
          .to<O>([](auto& o) -> auto& { return o.core.request_attempts; }),
      numberParam("reject_torque", kDefaultRejectTorqueNm, 0.0, 1000.0, "N m",
                  "a command beyond it is treated as garbage: zero, counted", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.reject_torque_nm; }),
      numberParam("max_torque", kDefaultMaxTorqueNm, 0.0, 1000.0, "N m",
                  "at the hip, at most reject_torque: commands are saturated here", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.max_torque_nm; }),
      numberParam("max_torque_rate", kDefaultMaxTorqueRateNmPerS, 0.0, 1e6, "N m/s",
                  "the torque sent changes at most this fast", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.max_torque_rate_nm_per_s; }),
      numberParam("gear_ratio", protocol::kDefaultGearRatio, 0.0, 1000.0,
                  "motor turns per hip turn", "the hip's gear (protocol.md 8)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.units.gear_ratio; }),
      numberParam("motor_counts_per_rev", protocol::kDefaultMotorCountsPerRev, 0.0, 1e9,
                  "counts per motor turn", "x4 quadrature (2500-line encoder)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.units.motor_counts_per_rev; }),
      numberParam("knee_counts_per_rev", protocol::kKneeCountsPerRev, 0.0, 1e9,
                  "counts per knee turn", "x4 quadrature (1000-pulse encoder)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.units.knee_counts_per_rev; }),
      numberParam("torque_constant", protocol::kDefaultTorqueConstantNmPerA, 0.0, 100.0,
                  "N m/A at the motor shaft", "the motor's datasheet value", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.units.torque_constant_nm_per_a; }),
      integerParam("hip_sign", 1, -1, 1, "1 or -1: the counting direction of the hip encoder")
          .to<O>([](auto& o) -> auto& { return o.core.signs[kHip]; }),
      integerParam("inner_knee_sign", 1, -1, 1, "1 or -1: the same, inner knee").to<O>([
      ](O & o) -> auto& { return o.core.signs[kInnerKnee]; }),
      integerParam("outer_knee_sign", 1, -1, 1, "1 or -1: the same, outer knee").to<O>([
      ](O & o) -> auto& { return o.core.signs[kOuterKnee]; }),
      integerParam("current_sign", 1, -1, 1, "1 or -1: the sense of the motor current").to<O>([
      ](O & o) -> auto& { return o.core.current_sign; }),
      numberParam("velocity_cutoff", kDefaultVelocityCutoffHz, 0.0, 1e4, "Hz",
                  "first-order filter on the velocity difference quotient", kOpen)
          .to<O>([](auto& o) -> auto& { return o.core.velocity_cutoff_hz; }),
      numberParam("joint_angle_margin", walker_control::kDefaultJointAngleMarginRad, 0.0, 0.5,
                  "rad",
                  "an angle this far outside the URDF's joint range, or a change between two "
                  "State frames this much beyond the velocity limit's, is a fault")
          .to<O>([](auto& o) -> auto& { return o.joint_margins.angle_margin_rad; }),
      numberParam("joint_velocity_factor", walker_control::kDefaultJointVelocityFactor, 1.0, 10.0,
                  "x the URDF's velocity limit",
                  "a joint rate beyond the URDF's limit times this is a fault")
          .to<O>([](auto& o) -> auto& { return o.joint_margins.velocity_factor; }),
      integerParam("max_motor_current", kDefaultMaxMotorCurrentMa, 1, 32767,
                   "mA: a measured or applied motor current beyond it is a fault (the amplifier's "
                   "3000 mA + 10 %)")
          .to<O>([](auto& o) -> auto& { return o.core.max_motor_current_ma; }),
      booleanParam("auto_enable", false,
                   "enable by itself when a controller publishes (never after a fault other than "
                   "the watchdog's, an e-stop or ~disable)")
          .to<O>([](auto& o) -> auto& { return o.core.auto_enable; }),
      textParam("robot_description_param", "robot_description",
                "the URDF: its joints' ranges and velocity limits bound the readings; its knee "
                "lower limits are the calibration pose's knee angles")
          .to(&O::robot_description_param),
      integerParam("calibration/hip_counts", 0, kIntMin, kIntMax,
                   "the count read in the calibration pose (the calibrate service measures it)")
          .to<O>([](auto& o) -> auto& { return o.core.calibration.counts_at_pose[kHip]; }),
      numberParam("calibration/hip_rad", 0.0, -3.2, 3.2, "rad", "the calibration pose's hip angle"),
      integerParam("calibration/inner_knee_counts", 0, kIntMin, kIntMax, "the same, inner knee")
          .to<O>([](auto& o) -> auto& { return o.core.calibration.counts_at_pose[kInnerKnee]; }),
      numberParam("calibration/inner_knee_rad", 0.0, -3.2, 3.2, "rad",
                  "the pose's inner knee angle; default: the URDF's inner_knee lower limit"),
      integerParam("calibration/outer_knee_counts", 0, kIntMin, kIntMax, "the same, outer knee")
          .to<O>([](auto& o) -> auto& { return o.core.calibration.counts_at_pose[kOuterKnee]; }),
      numberParam("calibration/outer_knee_rad", 0.0, -3.2, 3.2, "rad",
                  "the pose's outer knee angle; default: the URDF's outer_knee lower limit"),
  };
  return table;
}

// The rows of driverParams() that loadOptions reads itself, not bound to a field (the table test
// holds every other row bound): command_source, a node name or a list of them (a string or a
// list, which no row's type is); the calibration pose's angles, whose defaults are the URDF's knee
// stoppers, known only once the URDF of robot_description_param is read.
inline const std::set<std::string>& driverSpecialParams() {
  static const std::set<std::string> special = {"command_source", "calibration/hip_rad",
                                                "calibration/inner_knee_rad",
                                                "calibration/outer_knee_rad"};
  return special;
}

}  // namespace walker_driver
