// The knee stoppers of a walker URDF (the lower limits of inner_knee and outer_knee), ROS-free
// (urdfdom only): the controller's phase estimator and the driver's calibration pose read them
// here, without the simulator's model (library walker_control_urdf).
#pragma once

#include <string>

namespace walker_control {
// Reads the knee stoppers from a URDF string. Returns an empty string, or why not (naming the
// joint, or the limit of walker_control/xml_limits.h the text breaks: it is checked before
// urdfdom parses it).
std::string kneeStoppersFromUrdf(const std::string& urdf_xml, double* inner_rad, double* outer_rad);

}  // namespace walker_control
