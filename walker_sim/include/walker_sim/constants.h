// Constants shared by the walker packages' C++ code.
#pragma once

namespace walker_sim {
constexpr double kPi = 3.14159265358979323846;
// The one way to say degrees: x_deg * kRadPerDeg is in rad, x_rad * kDegPerRad in deg.
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double kDegPerRad = 180.0 / kPi;
}  // namespace walker_sim
