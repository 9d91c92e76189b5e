// walker_control's parameters (private, checked at start): one table of name, default, range,
// unit and meaning, from which the node reads and checks them and walker_control/README.md
// documents them (test_controller_params holds the README and config/controller.yaml to it).
#pragma once

#include <walker_ros_utils/param_table.h>

namespace walker_control {
const walker_ros_utils::ParamTable& controllerParams();
}  // namespace walker_control
