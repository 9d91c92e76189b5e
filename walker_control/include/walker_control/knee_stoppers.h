// The walker URDF's joint limits, ROS-free (urdfdom only; library walker_control_urdf): the knee
// stoppers (the lower limits of inner_knee and outer_knee: the controller's phase estimator and
// the driver's calibration pose) and the ranges and velocity limits of hip, inner_knee and
// outer_knee (the joint plausibility checks of the driver and the controller,
// walker_control/joint_plausibility.h), without the simulator's model.
#pragma once

#include <string>

#include "walker_control/joint_limits.h"

namespace walker_control {
// How far a knee stopper may hold the knee bent past straight (phi_off, 20 deg; the robot's is
// 2 deg): a lower limit of inner_knee or outer_knee must be in [-kMaxKneeStopperOffset_rad, 0].
// The model allows the same offsets (walker_sim's kKneeOffsetRange_rad, docs/model.md).
constexpr double kMaxKneeStopperOffset_rad = 0.3490658503988659;

// Reads the knee stoppers from a URDF string. Returns an empty string, or why not (naming the
// joint and its lower limit, or the limit of walker_control/xml_limits.h the text breaks: its
// size, nesting and numbers are checked by checkUrdfText before urdfdom parses it).
std::string kneeStoppersFromUrdf(const std::string& urdf_xml, double* inner_rad, double* outer_rad);

// Reads <limit lower upper velocity> of hip, inner_knee and outer_knee (in that order) from a
// URDF string: finite, lower < upper, velocity > 0. Returns an empty string, or why not (naming
// the joint and the limit, or the text's broken limit as above); *limits is untouched then.
std::string jointLimitsFromUrdf(const std::string& urdf_xml, WalkerJointLimits* limits);

}  // namespace walker_control
