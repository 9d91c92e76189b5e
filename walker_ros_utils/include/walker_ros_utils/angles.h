// The suite's angle constants, in its lowest package, so that the ROS-free core, the controller
// law, the driver's protocol and the tests all say pi and degrees one way. Header-only and free of
// ROS: including it links nothing.
#pragma once

namespace walker_angles {
constexpr double kPi = 3.14159265358979323846;
// The one way to say degrees: x_deg * kRadPerDeg is in rad, x_rad * kDegPerRad in deg.
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double kDegPerRad = 180.0 / kPi;
}  // namespace walker_angles
