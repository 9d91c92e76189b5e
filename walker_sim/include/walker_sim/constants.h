// The angle constants of walker_ros_utils/angles.h, under the core's namespace.
#pragma once

#include <walker_ros_utils/angles.h>

namespace walker_sim {
using walker_angles::kDegPerRad;
using walker_angles::kPi;
using walker_angles::kRadPerDeg;
}  // namespace walker_sim
