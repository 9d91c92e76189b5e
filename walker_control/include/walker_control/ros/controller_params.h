// walker_control's parameters (private, checked at start): one table of name, default, range,
// unit, meaning and the field each goes to, from which the node reads and checks them
// (walker_ros_utils::readTable) and walker_control/README.md documents them
// (test_controller_params holds the README and config/controller.yaml to it).
#pragma once

#include <walker_ros_utils/param_table.h>

#include <set>
#include <string>

#include "walker_control/joint_plausibility.h"
#include "walker_control/ros/controller_logic.h"

namespace walker_control {
// What the rows of controllerParams() are read into, each row bound to its field: the logic's
// options and the nodelet's own. The nodelet completes them (ControllerNodelet::loadOptions: the
// state sources resolved, the URDF's knee stoppers and joint limits).
struct ControllerNodeOptions {
  ControllerOptions logic;  // k, max_torque, theta3_source, max_stamp_ahead, knee_*
  double state_timeout_s = 0.05;
  std::string state_source;     // node names as given; the nodelet resolves them
  PlausibilityMargins margins;  // with the URDF's limits: logic.plausibility
  std::string robot_description_param;
};

const walker_ros_utils::ParamTable& controllerParams();
// The rows of controllerParams() that the nodelet reads itself, not bound to a field (the table
// test holds every other row bound): none.
const std::set<std::string>& controllerSpecialParams();
}  // namespace walker_control
